# The board and the main window (offscreen Qt), on the demo scenario.
find_package(Qt6 REQUIRED COMPONENTS Gui Test)
fovea_add_test(board_tests SOURCES anchor_occlusion_test.cpp board_inputs_test.cpp board_test.cpp backdrop_test.cpp views_test.cpp board_groups_test.cpp drop_point_test.cpp LIBS fovea_app Qt6::Test TIMEOUT 600)
target_compile_definitions(board_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}")

fovea_add_bench(board_bench SOURCES board_bench.cpp LIBS fovea_app)
if(TARGET board_bench)  # not with -DFOVEA_BUILD_BENCH=OFF
  target_compile_definitions(board_bench PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# `fovea render` end to end (the executable, a log written by `fovea sim`).
fovea_add_test(render_cli_tests SOURCES render_cli_test.cpp LIBS Qt6::Gui TIMEOUT 300)
target_include_directories(render_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_cli_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(render_cli_tests fovea)

# Edit mode in the window (offscreen QTest): an anchor dragged, undo/redo, Ctrl+S in place.
fovea_add_test(edit_mode_tests SOURCES edit_mode_test.cpp edit_groups_test.cpp level_options_test.cpp LIBS fovea_app Qt6::Test)
target_compile_definitions(edit_mode_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}")
