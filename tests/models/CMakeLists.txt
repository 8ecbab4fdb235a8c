fovea_add_test(models_tests
  SOURCES ring_test.cpp ring_concurrency_test.cpp signal_registry_test.cpp
  LIBS fovea::models)
fovea_add_tsan_test(models_tsan_tests SOURCES ring_concurrency_test.cpp)
