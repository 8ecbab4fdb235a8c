# fovea::instruments: unit tests and golden images (tests/instruments/golden/*.png).
# FOVEA_UPDATE_GOLDEN=1 rewrites the goldens; every run writes contact sheets of what it
# drew to <build>/tests/instruments_out/ for a person to look at.
fovea_add_test(instruments_tests
  SOURCES golden.cpp golden_test.cpp instrument_test.cpp lod_tree_test.cpp scale_test.cpp
  LIBS fovea::instruments)
target_compile_definitions(instruments_tests PRIVATE
  FOVEA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FOVEA_GOLDEN_OUT="${PROJECT_BINARY_DIR}/tests/instruments_out")
