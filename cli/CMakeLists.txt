add_executable(granudrag main.cpp)
target_link_libraries(granudrag PRIVATE granudrag_figures granudrag_pipeline CLI11::CLI11)
# Put the binary at the top of the build folder: build/granudrag.
set_target_properties(granudrag PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
