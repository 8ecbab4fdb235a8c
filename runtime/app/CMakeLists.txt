# The `fovea` executable: the command line and the Qt window (gui/).
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets)

add_executable(fovea
  main.cpp
  alarm_cli.cpp
  cli.cpp
  cmd_check.cpp
  cmd_decode.cpp
  cmd_open.cpp
  cmd_render.cpp
  cmd_replay.cpp
  cmd_run.cpp
  cmd_sim.cpp
  cmd_volume.cpp
  sample_log_source.cpp
  volume_project.cpp
  board/board_content.cpp
  board/board_inputs.cpp
  board/board_painter.cpp
  board/board_view.cpp
  gui/main_window.cpp
  gui/palette.cpp
  gui/signal_table.cpp
  gui/window_app.cpp
)
set_target_properties(fovea PROPERTIES AUTOMOC ON)
target_link_libraries(fovea PRIVATE fovea::engine fovea::instruments fovea::layouts Qt6::Widgets)
target_link_libraries(fovea PRIVATE fovea::volume)  # fovea volume (cmd_volume.cpp)
# QT_NO_KEYWORDS: our headers use `signals` and `emit` as plain names; Qt code here
# writes Q_SIGNALS and Q_EMIT.
target_compile_definitions(fovea PRIVATE
  QT_NO_KEYWORDS
  FOVEA_VERSION="${PROJECT_VERSION}"
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fovea_target_defaults(fovea)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/demo/ DESTINATION share/fovea/demo)
