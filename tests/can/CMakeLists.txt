# CAN: DBC parser and decoder, candump and ASC logs, log replay (can-a); the SocketCAN
# source, recorder and vcan VM tests (can-b) add their lines below theirs.
fovea_add_test(can_tests
  SOURCES log_test.cpp log_formats_test.cpp log_writer_test.cpp dbc_test.cpp decoder_test.cpp sim_can_test.cpp log_source_test.cpp
    log_index_test.cpp log_index_mdf4_test.cpp
  LIBS fovea::adapters)
target_include_directories(can_tests PRIVATE ${PROJECT_SOURCE_DIR})
# zlib: log_formats_test.cpp writes DZ blocks.
find_package(ZLIB REQUIRED)
target_link_libraries(can_tests PRIVATE ZLIB::ZLIB)
# generated_mdf4.h runs the test-only MDF4 writer (tests/support/mdf4_writer.py).
target_compile_definitions(can_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---- can-b: SocketCAN source, bus state, recorder (host unit tests in can_tests) and the
# vcan tests in a throwaway VM (tests/can/vm, label "vm").
target_sources(can_tests PRIVATE bus_state_test.cpp recorder_test.cpp socketcan_source_test.cpp)

# The vcan tests run inside a throwaway qemu VM booting Debian's kernel (the host's has no
# CAN): run_vm_tests.sh packs fovea, the driver below and can-utils into an initramfs,
# boots it once, runs every test in that boot and reads the result from the console.
add_executable(can_vm_tests vm/vcan_frames_test.cpp vm/vcan_bus_test.cpp vm/vcan_decode_test.cpp
  vm/vcan_silent_test.cpp vm/vcan_disk_full_test.cpp vm/vcan_sockets_test.cpp vm/vcan_flood_test.cpp vm/vm_util.cpp)
target_link_libraries(can_vm_tests PRIVATE fovea::adapters GTest::gtest GTest::gtest_main)
target_include_directories(can_vm_tests PRIVATE ${PROJECT_SOURCE_DIR})
fovea_target_defaults(can_vm_tests)
set_target_properties(can_vm_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
find_package(Qt6 REQUIRED COMPONENTS Core)  # where its platform plugins are, for the VM
set(FOVEA_QT_PLUGINS ${QT6_INSTALL_PREFIX}/${QT6_INSTALL_PLUGINS})
# iproute2's ss, which vcan_sockets_test.cpp asks for fovea's listening sockets.
find_program(FOVEA_SS ss REQUIRED)
add_test(NAME can_vm_tests
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vm/run_vm_tests.sh --work ${CMAKE_CURRENT_BINARY_DIR}/vm
    --bin $<TARGET_FILE:fovea> --bin $<TARGET_FILE:can_vm_tests> --bin ${FOVEA_SS}
    --data ${PROJECT_SOURCE_DIR}/docs/examples/vcan.toml=docs/examples/vcan.toml
    --data ${PROJECT_SOURCE_DIR}/models/demo/demo.dbc=models/demo/demo.dbc
    --data ${PROJECT_SOURCE_DIR}/tests/data/can/dbc/canboat__canboat.dbc
    --data ${PROJECT_SOURCE_DIR}/tests/data/can/logs/canboat__candumpSample3.txt
    --data ${PROJECT_SOURCE_DIR}/tests/data/can/dbc/cantools__foobar.dbc
    # fovea render inside the VM (vcan_silent_test.cpp): Qt's offscreen platform and a font.
    --host ${FOVEA_QT_PLUGINS}/platforms/libqoffscreen.so --host /etc/fonts
    --host /usr/share/fonts/truetype/dejavu
    -- /fovea/bin/can_vm_tests --gtest_color=no)
set_tests_properties(can_vm_tests PROPERTIES LABELS vm TIMEOUT 900)
# The recorder against candump's own way of logging (make bench).
fovea_add_bench(recorder_bench SOURCES recorder_bench.cpp LIBS fovea::adapters)

fovea_add_bench(can_bench SOURCES can_bench.cpp LIBS fovea::adapters)
# `fovea decode`, `fovea sim`, `fovea check FILE.dbc` through the executable.
fovea_add_test(can_cli_tests SOURCES cli_can_test.cpp log_index_cli_test.cpp replay_diagnostics_cli_test.cpp)
target_compile_definitions(can_cli_tests PRIVATE FOVEA_BIN="$<TARGET_FILE:fovea>" FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(can_cli_tests fovea)
# The BLF, TRC and ASC logs in tests/data frame for frame against Debian's python3-can.
add_test(NAME can_python_crosscheck
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_can_crosscheck.py $<TARGET_FILE:fovea>
    ${PROJECT_SOURCE_DIR}/tests/data/can/logs)
# The log index on a generated 1 GB log (written into build/bench): build MB/s against a
# plain read, seek latency against reading from the start.
fovea_add_bench(log_index_bench SOURCES log_index_bench.cpp LIBS fovea::adapters)
if(TARGET log_index_bench)
  target_compile_definitions(log_index_bench PRIVATE FOVEA_BENCH_DIR="${PROJECT_BINARY_DIR}/bench"
    FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
