# Semantic depth of field: the model, the box filter, the compositor.
fovea_add_test(sdof_tests
  SOURCES box_filter_test.cpp
  LIBS fovea::sdof)
