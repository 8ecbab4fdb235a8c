# Sparkplug B: the codec, topics and the control room's group state without a broker.
fovea_add_test(sparkplug_tests
  SOURCES payload_test.cpp group_state_test.cpp
  LIBS fovea::adapters)

# libFuzzer (clang, a separate build in the build folder) for a few seconds: payloads
# into the control room's group state.
add_test(NAME sparkplug_fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_BINARY_DIR}/sparkplug_fuzz 5)
set_tests_properties(sparkplug_fuzz PROPERTIES LABELS fuzz TIMEOUT 900)
