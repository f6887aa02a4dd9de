# fragaria_render: the OSMesa off-screen renderer (frames, videos) and the paper's
# figures. OSMesa/GL and OpenCV are included only in this folder's .cpp files;
# the only project header it depends on is sim/visual.h (no Bullet).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(fragaria_render STATIC
  image.cpp
  gl_context.cpp
  primitives.cpp
  camera.cpp
  scene_renderer.cpp
  demo_scene.cpp
  video.cpp
  plot_ticks.cpp
  plot_text.cpp
  figure_grasp.cpp
  curve_layout.cpp
  figure_curves.cpp
  figure_confusion.cpp)
target_include_directories(fragaria_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(fragaria_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fragaria_render
  PUBLIC Eigen3::Eigen fragaria_options
  PRIVATE PkgConfig::OSMESA ${OpenCV_LIBS})
