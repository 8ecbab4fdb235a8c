# The alarm engine, its journal and KPIs, the DOI engine, and the demo scenario's
# golden journal (tests/alarms/golden/).
fovea_add_test(alarms_tests
  SOURCES alarm_state_test.cpp alarm_engine_test.cpp kpi_test.cpp shelving_test.cpp property_test.cpp
    project_alarms_test.cpp doi_test.cpp doi_stage_test.cpp demo_test.cpp
  LIBS fovea::engine)
target_compile_definitions(alarms_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fovea_add_bench(alarm_bench SOURCES alarm_bench.cpp LIBS fovea::engine)
if(TARGET alarm_bench)
  target_compile_definitions(alarm_bench PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The command line: `fovea run --alarms` against the golden journal, `fovea replay`.
fovea_add_test(alarms_cli_tests SOURCES cli_alarms_test.cpp cli_replay_range_test.cpp)
target_compile_definitions(alarms_cli_tests PRIVATE FOVEA_BIN="$<TARGET_FILE:fovea>"
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(alarms_cli_tests fovea)

# The alarm engine's and the DOI stage's cross-thread paths under ThreadSanitizer.
set(_alarm_sources alarm_engine.cpp alarm_engine_commands.cpp alarm_state.cpp detail/detector.cpp journal.cpp
  kpi.cpp names.cpp rule.cpp shelving_store.cpp)
list(TRANSFORM _alarm_sources PREPEND ${PROJECT_SOURCE_DIR}/runtime/alarms/)
fovea_add_tsan_test(alarms_tsan_tests
  SOURCES threads_test.cpp ${_alarm_sources}
    ${PROJECT_SOURCE_DIR}/runtime/doi/doi_engine.cpp ${PROJECT_SOURCE_DIR}/runtime/doi/doi_stage.cpp
    ${PROJECT_SOURCE_DIR}/runtime/doi/focus_interest.cpp
    ${PROJECT_SOURCE_DIR}/runtime/duration.cpp ${PROJECT_SOURCE_DIR}/runtime/atomic_file.cpp
    ${PROJECT_SOURCE_DIR}/adapters/replay/sample_log_format.cpp
    ${PROJECT_SOURCE_DIR}/models/quality.cpp ${PROJECT_SOURCE_DIR}/models/diagnostic.cpp
    ${PROJECT_SOURCE_DIR}/models/signal_registry.cpp ${PROJECT_SOURCE_DIR}/layouts/focus.cpp
  LIBS fmt::fmt glm::glm)
