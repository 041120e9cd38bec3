# Renderer tests: pixels of known primitives, text boxes, colour maps,
# marching squares, ticks, PNG files and image comparison; plus the demo
# program that renders example figures into build/render-demo/.
granudrag_test(granudrag_render_tests
  SOURCES test_raster.cpp test_text.cpp test_colormap.cpp test_contour.cpp test_ticks.cpp
          test_png.cpp test_stroke.cpp test_plot.cpp test_vector.cpp test_movie.cpp
          lsan_suppressions.cpp
  LIBS granudrag_render
  LABELS render)

add_executable(granudrag_render_demo render_demo.cpp lsan_suppressions.cpp)
target_compile_definitions(granudrag_render_demo PRIVATE GRANUDRAG_DEMO_DIR="${PROJECT_BINARY_DIR}/render-demo")
target_link_libraries(granudrag_render_demo PRIVATE granudrag_render)
add_test(NAME render_demo
  COMMAND granudrag_render_demo ${PROJECT_BINARY_DIR}/render-demo
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(render_demo PROPERTIES LABELS render TIMEOUT 120)
