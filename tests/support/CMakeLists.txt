# The shared test support (golden images and their tolerance policy, files, temporary
# folders) tested on its own.
find_package(Qt6 REQUIRED COMPONENTS Gui)
fovea_add_test(test_support_tests SOURCES support_test.cpp LIBS Qt6::Gui)
