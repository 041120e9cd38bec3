# Fuzzing the two readers of untrusted bytes with libFuzzer (clang, Debian's
# clang and libclang-rt-14-dev): the config loader and the artifact reader.
# A project of its own, so that it builds only what it fuzzes, with clang and
# AddressSanitizer + UndefinedBehaviorSanitizer, without touching the main
# build. `make fuzz` configures it into build-fuzz/ and runs each target
# (docs/reliability.md).
cmake_minimum_required(VERSION 3.25)
project(granudrag_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Threads REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GSL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(OpenSSL REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(YAML yaml-cpp::yaml-cpp)
else()
  set(YAML yaml-cpp)
endif()

set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/../src)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_library(fuzzed STATIC
  ${SRC}/io/config.cpp ${SRC}/io/sha256.cpp ${SRC}/io/artifact_file.cpp
  ${SRC}/model/parameters.cpp ${SRC}/model/system_size.cpp)
target_include_directories(fuzzed PUBLIC ${SRC})
target_compile_options(fuzzed PRIVATE ${SANITIZE} -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzed PUBLIC ${YAML} nlohmann_json::nlohmann_json OpenSSL::Crypto hdf5::hdf5
  GSL::gsl Threads::Threads)

foreach(t fuzz_config fuzz_artifact)
  add_executable(${t} ${t}.cpp)
  target_compile_options(${t} PRIVATE ${SANITIZE} -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${t} PRIVATE fuzzed)
endforeach()

# Seeds for the artifact fuzzer: small artifacts of every dataset kind, in
# the current form and in the older form without the checksum block.
add_executable(fuzz_seed_artifacts seed_artifacts.cpp)
target_compile_options(fuzz_seed_artifacts PRIVATE ${SANITIZE})
target_link_options(fuzz_seed_artifacts PRIVATE -fsanitize=address,undefined)
target_link_libraries(fuzz_seed_artifacts PRIVATE fuzzed)
