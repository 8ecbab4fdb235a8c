# make soak (tests/soak/run_soak.sh): long runs against faults, not part of make test.
# The writer and judge of the kill -9 part (kill_save.sh).
add_executable(fovea_soak_driver save_driver.cpp)
target_link_libraries(fovea_soak_driver PRIVATE fovea::engine)
target_include_directories(fovea_soak_driver PRIVATE ${PROJECT_SOURCE_DIR})
fovea_target_defaults(fovea_soak_driver)
set_target_properties(fovea_soak_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
