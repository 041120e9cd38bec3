# Off-screen renderer: OSMesa (GL 4.5 core, llvmpipe), FreeType text, libpng;
# PDF and SVG of the same pages through cairo; movies through FFmpeg's libraries.
# Never link libGL here: beside libOSMesa it silently breaks every draw.
add_library(granudrag_render STATIC
  canvas.cpp
  color.cpp
  contour.cpp
  gl_context.cpp
  image.cpp
  movie.cpp
  plot.cpp
  stroke.cpp
  text.cpp
  ticks.cpp
  vector.cpp)
target_include_directories(granudrag_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(granudrag_render PUBLIC PkgConfig::OSMESA PNG::PNG Freetype::Freetype PkgConfig::CAIRO
                      PkgConfig::LIBAV
                      Threads::Threads)
