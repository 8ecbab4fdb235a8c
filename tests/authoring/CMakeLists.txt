# The project generator (runtime/authoring): its choices on their own, and `fovea new`
# end to end on every DBC in tests/data (check, render --layout without overlaps).
fovea_add_test(authoring_tests
  SOURCES authoring_test.cpp group_merge_test.cpp
  LIBS fovea::engine)
target_compile_definitions(authoring_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Boards generated for projects without [[group]] and for sample logs (issue #25).
fovea_add_test(generated_board_tests
  SOURCES generated_board_test.cpp
  LIBS fovea::engine)
target_compile_definitions(generated_board_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(Qt6 REQUIRED COMPONENTS Core)
fovea_add_test(new_cli_tests SOURCES new_cli_test.cpp LIBS Qt6::Core TIMEOUT 600)
target_compile_definitions(new_cli_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(new_cli_tests fovea)

# Generated boards from the command line: the examples without groups (a pymodbus peer,
# a demo log), a sample log without a project, `fovea new --from`.
fovea_add_test(generated_board_cli_tests SOURCES generated_board_cli_test.cpp LIBS Qt6::Core
  TIMEOUT 600)
target_compile_definitions(generated_board_cli_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(generated_board_cli_tests fovea)

# The window's File > Save project as... on a project made in memory (offscreen).
find_package(Qt6 REQUIRED COMPONENTS Widgets)
fovea_add_test(project_in_memory_tests SOURCES project_in_memory_test.cpp LIBS fovea_app)
target_compile_definitions(project_in_memory_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
