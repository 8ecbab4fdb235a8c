# make soak (tests/soak/run_soak.sh): long runs against faults and bad input; make test
# runs them briefly (soak_quick below). The writer and judge of the kill -9 part (kill_save.sh).
add_executable(fovea_soak_driver save_driver.cpp)
target_link_libraries(fovea_soak_driver PRIVATE fovea::engine)
target_include_directories(fovea_soak_driver PRIVATE ${PROJECT_SOURCE_DIR})
fovea_target_defaults(fovea_soak_driver)
set_target_properties(fovea_soak_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

# make test runs the parts briefly (FOVEA_SOAK_SCALE=0.05: a few kills, one seed per
# damage, each Modbus fault once), so the scripts and their judges keep working; make
# soak runs them in full. The vm part's tests (disk full, listening sockets) run in
# can_vm_tests instead of a second boot here.
add_test(NAME soak_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_soak.sh ${PROJECT_BINARY_DIR}
  kill_save damaged_replay modbus_faults)
set_tests_properties(soak_quick PROPERTIES LABELS soak TIMEOUT 600
  ENVIRONMENT "FOVEA_SOAK_SCALE=0.05;FOVEA_SOAK_OUT=${PROJECT_BINARY_DIR}/tests/soak_quick")
