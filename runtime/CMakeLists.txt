# fovea::engine — engine thread, ingest queue, clocks, project files, sessions. No Qt.
add_library(fovea_engine STATIC
  alarms/alarm_engine.cpp
  alarms/alarm_engine_commands.cpp
  alarms/alarm_engine_state.cpp
  alarms/alarm_state.cpp
  alarms/detail/detector.cpp
  alarms/journal.cpp
  alarms/kpi.cpp
  alarms/names.cpp
  alarms/rule.cpp
  alarms/shelving_store.cpp
  atomic_file.cpp
  authoring/board_grid.cpp
  authoring/board_placement.cpp
  authoring/bookkeeping.cpp
  authoring/dbc_project.cpp
  authoring/detail/dbc_notes.cpp
  authoring/detail/message_groups.cpp
  authoring/generated_board.cpp
  authoring/group_merge.cpp
  authoring/sample_log_project.cpp
  authoring/signal_natures.cpp
  authoring/instrument_choice.cpp
  authoring/log_survey.cpp
  can_buses.cpp
  checkpoint.cpp
  checkpoint_file.cpp
  clock.cpp
  doi/doi_engine.cpp
  doi/doi_stage.cpp
  doi/focus_interest.cpp
  doi/screen_doi.cpp
  byte_size.cpp
  duration.cpp
  engine.cpp
  engine_thread.cpp
  ingest_queue.cpp
  modbus_devices.cpp
  project_alarms.cpp
  project_brushes.cpp
  project_buses.cpp
  project_check.cpp
  project_devices.cpp
  project_doi.cpp
  project_edit.cpp
  project_groups.cpp
  project_loader.cpp
  project_record.cpp
  project_scene.cpp
  project_sdof.cpp
  project_signals.cpp
  project_views.cpp
  project_volume.cpp
  project_writer.cpp
  project_writer_board.cpp
  project_writer_devices.cpp
  report/detail/svg.cpp
  report/html_report.cpp
  report/report_collector.cpp
  detail/table_regions.cpp
  detail/toml_reader.cpp
  detail/toml_writer.cpp
  late_data_journal.cpp
  session.cpp
  sparkplug_buses.cpp
  view_boards.cpp
)
add_library(fovea::engine ALIAS fovea_engine)
# Boost.Serialization: checkpoint files (checkpoint_file.cpp).
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
target_link_libraries(fovea_engine
  PUBLIC fovea::models fovea::adapters fovea::layouts fmt::fmt
  PRIVATE fovea::explore tomlplusplus::tomlplusplus Boost::serialization)
fovea_target_defaults(fovea_engine)

add_subdirectory(app)
