# Semantic depth of field: the model, the box filter and the compositor (Qt-free),
# and the overview panel, board de-emphasis and calibration (Qt), driven by the demo
# vehicle through the engine. Golden images in tests/sdof/golden/ (FOVEA_UPDATE_GOLDEN=1
# rewrites them); every run writes what it drew to <build>/tests/sdof_out/.
find_package(Qt6 REQUIRED COMPONENTS Test)
fovea_add_test(sdof_tests
  SOURCES blur_model_test.cpp box_filter_test.cpp compositor_test.cpp golden.cpp overview_test.cpp panel_test.cpp
  LIBS fovea::sdof_panel fovea::engine Qt6::Test)
target_compile_definitions(sdof_tests PRIVATE
  QT_NO_KEYWORDS
  FOVEA_SDOF_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FOVEA_SDOF_OUT="${PROJECT_BINARY_DIR}/tests/sdof_out")
