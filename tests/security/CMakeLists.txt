# Security defaults (issue #24 item 4), checked on the running executable with real peers.
fovea_add_test(security_tests SOURCES no_listen_test.cpp TIMEOUT 300)
target_compile_definitions(security_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(security_tests fovea)
