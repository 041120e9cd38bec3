cmake_minimum_required(VERSION 3.25)
project(granudrag VERSION 0.1.0 LANGUAGES C CXX)

# Build policy.
#   * C++20, optimised (-O2) by default.
#   * -ffp-contract=off, and never -ffast-math or -march=native: every artifact
#     and every figure must be bit-reproducible across machines of this class
#     and across thread counts. Fused multiply-adds, reassociation and
#     CPU-specific instruction selection all change the last bits of a
#     floating-point sum, and a DEM trajectory amplifies those bits into a
#     different packing within a few thousand steps.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_C_FLAGS_RELEASE "-O2")
# -fno-math-errno: sqrt never sets errno, so it compiles to the instruction
# (the value is the correctly rounded root either way).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math -fno-math-errno)

# Optional instruction set for the DEM engine (src/dem/CMakeLists.txt). The
# default is the portable x86-64 baseline. GRANUDRAG_ARCH=x86-64-v3 (AVX2)
# lets the vectoriser run the disk pair loop four pairs at a time with
# gathers. Auto-vectorisation never reorders a sum here (floating-point
# reductions are only vectorised under -ffast-math, and contraction into FMA
# is off), so that build gives the same bits. Only the engine gets the flag:
# Eigen's hand-written SIMD kernels choose their packet width, and so their
# summation order, from the instruction set, which would change the last
# bits of the stress fit. The golden-hash tests and the ci profile check it
# (docs/performance.md).
set(GRANUDRAG_ARCH "" CACHE STRING "Optional -march value for the DEM engine (empty: portable x86-64; x86-64-v3: AVX2)")

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(GSL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(OpenSSL REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg cairo-ft)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
find_package(GTest REQUIRED)
find_package(benchmark CONFIG)

if(TARGET yaml-cpp::yaml-cpp)
  set(GRANUDRAG_YAML yaml-cpp::yaml-cpp)
else()
  set(GRANUDRAG_YAML yaml-cpp)
endif()

# Libraries (src/ never includes pipeline/ or figures/).
add_subdirectory(src/model)
add_subdirectory(src/io)
add_subdirectory(src/dem)
add_subdirectory(src/analysis)
add_subdirectory(src/render)
# The pipeline (stages, artifact store, runner) and the command line.
add_subdirectory(pipeline)
add_subdirectory(figures)
add_subdirectory(cli)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
