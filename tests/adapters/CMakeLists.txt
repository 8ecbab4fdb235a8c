fovea_add_test(sim_tests SOURCES sim_test.cpp LIBS fovea::adapters)
fovea_add_test(pacer_tests SOURCES pacer_test.cpp LIBS fovea::adapters)
fovea_add_test(source_status_tests SOURCES source_status_test.cpp LIBS fovea::adapters)
fovea_add_tsan_test(source_status_tsan_tests
  SOURCES source_status_test.cpp ${PROJECT_SOURCE_DIR}/adapters/source_status.cpp)
fovea_add_test(sample_log_tests SOURCES sample_log_test.cpp LIBS fovea::adapters)
