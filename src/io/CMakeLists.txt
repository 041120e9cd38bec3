add_library(granudrag_io STATIC config.cpp sha256.cpp artifact_file.cpp)
target_include_directories(granudrag_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granudrag_io
  PUBLIC ${GRANUDRAG_YAML} nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto hdf5::hdf5 hdf5::hdf5_hl Threads::Threads)
