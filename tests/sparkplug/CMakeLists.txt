# Sparkplug B: the codec, topics and the control room's group state without a broker;
# then the whole path through Debian's mosquitto with `fovea edge` processes and a
# control room (sparkplug_broker_tests), and independent clients (mosquitto_pub,
# python3-paho-mqtt with python3-protobuf).
fovea_add_test(sparkplug_tests
  SOURCES payload_test.cpp group_state_test.cpp project_bus_test.cpp disk_buffer_test.cpp
  LIBS fovea::adapters fovea::engine)

find_package(nlohmann_json 3 REQUIRED)
fovea_add_test(sparkplug_broker_tests
  SOURCES broker_test.cpp interop_test.cpp buffer_test.cpp outage_test.cpp stop_test.cpp
    replay_late_test.cpp subscriber.cpp
  LIBS fovea::adapters nlohmann_json::nlohmann_json
  TIMEOUT 900)
target_compile_definitions(sparkplug_broker_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(sparkplug_broker_tests fovea)

# Store and forward: the buffer's resend rate against the live rate of the same edge.
fovea_add_bench(sparkplug_bench SOURCES buffer_bench.cpp LIBS fovea::adapters)

# Item 6: samples/s and latency end to end, edge -> mosquitto -> control room engine, beside
# python3-paho-mqtt publishing the same samples as JSON through the same broker.
fovea_add_bench(sparkplug_e2e_bench SOURCES e2e_bench.cpp subscriber.cpp
  LIBS fovea::adapters fovea::engine nlohmann_json::nlohmann_json)
if(TARGET sparkplug_e2e_bench)
  target_compile_definitions(sparkplug_e2e_bench PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
