# The shared test support (golden images and their tolerance policy, files, temporary
# folders) tested on its own.
find_package(Qt6 REQUIRED COMPONENTS Gui)
fovea_add_test(test_support_tests SOURCES support_test.cpp LIBS Qt6::Gui)
# The test-only MDF4 writer (mdf4_writer.py: fuzz seeds, the damaged-replay soak) against
# `fovea decode --frames`, every variant, frames known from python-can's candump reader.
add_test(NAME mdf4_writer_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mdf4_writer_test.py $<TARGET_FILE:fovea>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mdf4_writer_out)
set_tests_properties(mdf4_writer_test PROPERTIES TIMEOUT 300)  # unlabelled, as can_python_crosscheck
