# The explore panel's core (issue #22): the time grid and items, axes and mappings,
# brush expressions (arithmetic against hand-computed items, located errors), focused
# intervals and their jumps, and the rasteriser (golden images in tests/explore/golden/,
# FOVEA_UPDATE_GOLDEN=1 rewrites them; every run writes what it drew to
# <build>/tests/explore_out/).
find_package(Qt6 REQUIRED COMPONENTS Gui)
fovea_add_test(explore_tests
  SOURCES axes_test.cpp brush_test.cpp density_test.cpp grid_test.cpp plot_renderer_test.cpp
    project_brush_test.cpp strip_raster_test.cpp
  LIBS fovea::explore fovea::engine Qt6::Gui)
target_compile_definitions(explore_tests PRIVATE
  FOVEA_EXPLORE_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FOVEA_EXPLORE_OUT="${PROJECT_BINARY_DIR}/tests/explore_out")

# The panel's hit tests and the interactive widget offscreen (gestures, render thread).
find_package(Qt6 REQUIRED COMPONENTS Test)
fovea_add_test(explore_panel_tests SOURCES hit_test_test.cpp explore_view_test.cpp scatter_test.cpp
  LIBS fovea::explore_panel Qt6::Test)
target_compile_definitions(explore_panel_tests PRIVATE
  FOVEA_EXPLORE_OUT="${PROJECT_BINARY_DIR}/tests/explore_out")

# `fovea explore` and `fovea render --panel explore` on a real NMEA 2000 log.
if(TARGET fovea)
  fovea_add_test(explore_cli_tests SOURCES cli_explore_test.cpp LIBS Qt6::Gui)
  target_compile_definitions(explore_cli_tests PRIVATE
    FOVEA_BIN="$<TARGET_FILE:fovea>" FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FOVEA_EXPLORE_OUT="${PROJECT_BINARY_DIR}/tests/explore_out")
  add_dependencies(explore_cli_tests fovea)
endif()

# make bench: 10^6 items x 10 axes at 1600x900 on 2 threads against a naive QPainter
# polyline renderer and a naive brush interpreter in the same run.
fovea_add_bench(explore_bench SOURCES explore_bench.cpp LIBS fovea::explore Qt6::Gui)
