# Semantic depth of field: the model, the box filter, the compositor.
fovea_add_test(sdof_tests
  SOURCES blur_model_test.cpp box_filter_test.cpp compositor_test.cpp
  LIBS fovea::sdof)
