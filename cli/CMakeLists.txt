# The git commit and tree state, refreshed at every build (--version and the
# .run.json sidecars); the project version comes from project().
set(GRANUDRAG_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version_info.h)
add_custom_target(granudrag_version_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${GRANUDRAG_VERSION_HEADER}
          -P ${PROJECT_SOURCE_DIR}/scripts/version-info.cmake
  BYPRODUCTS ${GRANUDRAG_VERSION_HEADER}
  COMMENT "git commit for --version")

add_executable(granudrag main.cpp params.cpp version.cpp table.cpp export.cpp suggest.cpp)
add_dependencies(granudrag granudrag_version_info)
target_include_directories(granudrag PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR})
target_compile_definitions(granudrag PRIVATE GRANUDRAG_VERSION="${PROJECT_VERSION}")
target_link_libraries(granudrag PRIVATE granudrag_figures granudrag_pipeline CLI11::CLI11)
# Put the binary at the top of the build folder: build/granudrag.
set_target_properties(granudrag PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
