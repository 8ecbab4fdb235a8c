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
  detail/local_modes.cpp
  detail/ray_caster.cpp
  detail/ray_spans.cpp
)
add_library(fovea::volume ALIAS fovea_volume)
target_include_directories(fovea_volume PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_volume PUBLIC fovea::models glm::glm Threads::Threads PRIVATE ZLIB::ZLIB)
fovea_target_defaults(fovea_volume)

# fovea_volume_panel: the dockable Qt panel around the core (orbit, zoom, preview while
# dragging, per-object style editor, focus+context animation).
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets)
add_library(fovea_volume_panel STATIC panel/volume_panel.cpp panel/volume_panel.h)
add_library(fovea::volume_panel ALIAS fovea_volume_panel)
set_target_properties(fovea_volume_panel PROPERTIES AUTOMOC ON)
target_link_libraries(fovea_volume_panel PUBLIC fovea::volume Qt6::Widgets)
target_compile_definitions(fovea_volume_panel PRIVATE QT_NO_KEYWORDS)
fovea_target_defaults(fovea_volume_panel)
