# fovea::instruments: unit tests and golden images (tests/instruments/golden/*.png).
# FOVEA_UPDATE_GOLDEN=1 rewrites the goldens; every run writes contact sheets of what it
# drew to <build>/tests/instruments_out/ for a person to look at.
fovea_add_test(instruments_tests
  SOURCES golden.cpp golden_test.cpp instrument_test.cpp lod_tree_test.cpp scale_test.cpp
  LIBS fovea::instruments)
target_compile_definitions(instruments_tests PRIVATE
  FOVEA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FOVEA_GOLDEN_OUT="${PROJECT_BINARY_DIR}/tests/instruments_out")

# make bench: 1,000 mixed instruments at 1080p, ours (static cache + dirty repaint)
# against the naive repaint-everything loop.
fovea_add_bench(instruments_bench SOURCES instruments_bench.cpp LIBS fovea::instruments)
