fovea_add_test(models_tests
  SOURCES parallel_test.cpp ring_test.cpp ring_concurrency_test.cpp ring_merge_test.cpp
    signal_registry_test.cpp resident_history_test.cpp
  LIBS fovea::models)
fovea_add_tsan_test(models_tsan_tests
  SOURCES parallel_test.cpp ring_concurrency_test.cpp ring_merge_test.cpp
    ${PROJECT_SOURCE_DIR}/models/parallel.cpp)
