fovea_add_test(runtime_tests
  SOURCES engine_test.cpp engine_late_test.cpp ingest_queue_test.cpp project_groups_test.cpp
    project_test.cpp project_paths_test.cpp
    project_writer_test.cpp project_edit_test.cpp project_views_test.cpp session_wait_test.cpp
  LIBS fovea::engine)
target_compile_definitions(runtime_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The engine's threads and queue under ThreadSanitizer.
fovea_add_tsan_test(runtime_tsan_tests
  SOURCES engine_test.cpp ingest_queue_test.cpp
    ${PROJECT_SOURCE_DIR}/runtime/engine.cpp ${PROJECT_SOURCE_DIR}/runtime/engine_thread.cpp
    ${PROJECT_SOURCE_DIR}/runtime/ingest_queue.cpp ${PROJECT_SOURCE_DIR}/runtime/clock.cpp
    ${PROJECT_SOURCE_DIR}/models/process_model.cpp ${PROJECT_SOURCE_DIR}/models/signal_registry.cpp
    ${PROJECT_SOURCE_DIR}/models/quality.cpp ${PROJECT_SOURCE_DIR}/models/diagnostic.cpp
  LIBS fmt::fmt)

fovea_add_test(cli_tests SOURCES cli_test.cpp cli_live_test.cpp project_edit_cli_test.cpp
  LIBS fovea::engine)
target_compile_definitions(cli_tests PRIVATE FOVEA_BIN="$<TARGET_FILE:fovea>" FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests fovea)

# can-b: [record] and SocketCAN buses in a session.
target_sources(runtime_tests PRIVATE project_record_test.cpp)

# fovea replay --report: the collector, and the HTML in Debian's headless Chromium.
fovea_add_test(report_tests SOURCES report_test.cpp LIBS fovea::engine)
target_compile_definitions(report_tests PRIVATE FOVEA_BIN="$<TARGET_FILE:fovea>" FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(report_tests fovea)

# Engine checkpoints: a replay restored at a checkpoint continues as the straight one.
fovea_add_test(checkpoint_tests SOURCES checkpoint_test.cpp LIBS fovea_app TIMEOUT 300)
target_include_directories(checkpoint_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(checkpoint_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(checkpoint_tests fovea)

# A seek in a 1 GB log from engine checkpoints against playing from the start (make bench).
fovea_add_bench(seek_bench SOURCES seek_bench.cpp LIBS fovea_app)
if(TARGET seek_bench)
  target_compile_definitions(seek_bench PRIVATE FOVEA_BENCH_DIR="${PROJECT_BINARY_DIR}/bench"
    FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
  target_include_directories(seek_bench PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(seek_bench fovea)
endif()
