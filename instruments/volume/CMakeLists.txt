# fovea_volume: the Qt-free two-level volume renderer (thesis chapters 2-3): prepared
# volumes with gradients and bricks, per-object local modes, global compositing,
# clipping, focus+context styles, PNG output. RGBA buffers in, RGBA buffers out.
find_package(ZLIB REQUIRED)
add_library(fovea_volume STATIC
  focus_context.cpp
  volume_source.cpp
  png.cpp
  render_volume.cpp
  renderer.cpp
  detail/ray_caster.cpp
)
add_library(fovea::volume ALIAS fovea_volume)
target_include_directories(fovea_volume PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_volume PUBLIC fovea::models glm::glm Threads::Threads PRIVATE ZLIB::ZLIB)
fovea_target_defaults(fovea_volume)
