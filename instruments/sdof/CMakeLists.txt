# fovea_sdof: the Qt-free semantic depth of field core (thesis chapter 6): relevance to
# blur, animation and auto-focus, the generalised box filter and the multithreaded
# compositor (on the shared thread pool of models/parallel.h). RGBA buffers in, RGBA buffers out.
add_library(fovea_sdof STATIC
  blur_function.cpp
  box_filter.cpp
  camera.cpp
  compositor.cpp
  depth_of_field.cpp
  settings.cpp
  detail/box_kernels.cpp
  detail/composite_plan.cpp
  detail/pixel_ops.cpp
)
add_library(fovea::sdof ALIAS fovea_sdof)
target_include_directories(fovea_sdof PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_sdof PUBLIC fovea::models)
fovea_target_defaults(fovea_sdof)

# fovea_sdof_panel: the thin Qt part — the signal overview (sparkline tiles rendered
# to a QImage), its widget, board de-emphasis on QImage layers, and the calibration
# dialog with its QSettings.
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets)
add_library(fovea_sdof_panel STATIC
  board_blur.cpp
  calibration.cpp
  overview.cpp
  overview_dock.cpp
  overview_panel.cpp
  signal_overview.cpp
  detail/lens_layout.cpp
  detail/tile_painter.cpp
)
add_library(fovea::sdof_panel ALIAS fovea_sdof_panel)
set_target_properties(fovea_sdof_panel PROPERTIES AUTOMOC ON)
target_link_libraries(fovea_sdof_panel PUBLIC fovea::sdof fovea::models Qt6::Core Qt6::Gui Qt6::Widgets)
target_compile_definitions(fovea_sdof_panel PRIVATE QT_NO_KEYWORDS)
fovea_target_defaults(fovea_sdof_panel)
