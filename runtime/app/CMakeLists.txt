# The application: everything of `fovea` except main() lives in the fovea_app library,
# so the GUI and command tests link the same code the executable runs.
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets Svg)  # Svg: 2D backdrops
find_package(CLI11 CONFIG REQUIRED)  # Debian's libcli11-dev, header-only

# The alarm banner and list need only the engine, Qt Widgets and the palette: a library
# of their own, so that their tests (tests/app) link them without waiting for the rest.
add_library(fovea_alarm_ui STATIC
  gui/alarm_banner.cpp
  gui/alarm_feed.cpp
  gui/alarm_list.cpp
  gui/alarm_style.cpp
  gui/alarm_table.cpp
  gui/palette.cpp
)
set_target_properties(fovea_alarm_ui PROPERTIES AUTOMOC ON)
target_include_directories(fovea_alarm_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_alarm_ui PUBLIC fovea::engine fovea::instruments Qt6::Widgets)
target_compile_definitions(fovea_alarm_ui PUBLIC QT_NO_KEYWORDS)
# Widgets see a session only through runtime/session_view.h: under this definition
# runtime/engine.h and runtime/alarms/alarm_engine.h stop the build with an #error.
target_compile_definitions(fovea_alarm_ui PRIVATE FOVEA_SESSION_VIEW_ONLY)
fovea_target_defaults(fovea_alarm_ui)

# The widgets and the window's set-up see a session only through its SessionView, as
# fovea_alarm_ui does. Not among them: the places that own sessions (gui/window_app.cpp's
# open_window(), gui/replay_window.cpp's controller, the commands).
set(fovea_widget_sources
  board/anchor_occlusion.cpp
  board/backdrop.cpp
  board/anchor_handles.cpp
  board/blur_worker.cpp
  board/board_content.cpp
  board/board_inputs.cpp
  board/board_painter.cpp
  board/board_view.cpp
  board/board_view_groups.cpp
  board/drop_point.cpp
  board/follow_groups.cpp
  board/signal_drag.cpp
  gui/alarm_dialog.cpp
  gui/explore_dock.cpp
  gui/explore_window.cpp
  gui/form_fields.cpp
  gui/group_inspector.cpp
  gui/level_options_form.cpp
  gui/main_window.cpp
  gui/main_window_settings.cpp
  gui/project_editor.cpp
  gui/replay_timeline.cpp
  gui/signal_table.cpp
  gui/view_alarms.cpp
  gui/view_tabs.cpp
  gui/window_setup.cpp
)
set_source_files_properties(${fovea_widget_sources}
  PROPERTIES COMPILE_DEFINITIONS FOVEA_SESSION_VIEW_ONLY)

add_library(fovea_app STATIC
  alarm_cli.cpp
  cli.cpp
  cli_values.cpp
  cmd_check.cpp
  cmd_convert.cpp
  cmd_decode.cpp
  cmd_demo.cpp
  cmd_edge.cpp
  cmd_explore.cpp
  cmd_index.cpp
  terminal_progress.cpp
  cmd_new.cpp
  new_from.cpp
  cmd_open.cpp
  cmd_render.cpp
  cmd_replay.cpp
  cmd_run.cpp
  cmd_sim.cpp
  cmd_volume.cpp
  dbc_options.cpp
  explore_items.cpp
  headless_run.cpp
  history_items.cpp
  interrupt_watch.cpp
  render_explore.cpp
  replay_checkpoints.cpp
  replay_setup.cpp
  run_outputs.cpp
  volume_project.cpp
  gui/replay_explore.cpp
  gui/replay_window.cpp
  gui/window_app.cpp
  ${fovea_widget_sources}
)
set_target_properties(fovea_app PROPERTIES AUTOMOC ON)
target_include_directories(fovea_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_app PUBLIC fovea_alarm_ui fovea::engine fovea::instruments fovea::layouts Qt6::Widgets Qt6::Svg)
target_link_libraries(fovea_app PRIVATE CLI11::CLI11)  # the command line (cli.cpp, cmd_*.cpp)
target_link_libraries(fovea_app PUBLIC fovea::volume fovea::volume_panel)  # fovea volume, the volume dock
target_link_libraries(fovea_app PUBLIC fovea::sdof_panel)  # the signal overview dock, render --panel sdof
target_link_libraries(fovea_app PUBLIC fovea::explore fovea::explore_panel)  # fovea explore, render --panel explore
# QT_NO_KEYWORDS: our headers use `signals` and `emit` as plain names; Qt code here
# writes Q_SIGNALS and Q_EMIT.
target_compile_definitions(fovea_app PUBLIC QT_NO_KEYWORDS PRIVATE
  FOVEA_VERSION="${PROJECT_VERSION}")
# Only cli.cpp needs the source folder (the demo project of an uninstalled build); a
# definition on the whole target would make ccache miss every file in another checkout.
set_source_files_properties(cli.cpp PROPERTIES
  COMPILE_DEFINITIONS FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fovea_target_defaults(fovea_app)

add_executable(fovea main.cpp)
target_link_libraries(fovea PRIVATE fovea_app)
target_compile_definitions(fovea PRIVATE FOVEA_VERSION="${PROJECT_VERSION}")
fovea_target_defaults(fovea)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/demo/ DESTINATION share/fovea/demo)
