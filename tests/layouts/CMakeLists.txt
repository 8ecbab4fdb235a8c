# Layouts and the scene model it builds on (models/scene): unit and property tests.
fovea_add_test(layouts_tests
  SOURCES
    anchoring_focus_test.cpp
    board_layout_test.cpp
    camera_test.cpp
    layout_json_test.cpp
    lod_budget_test.cpp
    obj_loader_test.cpp
    spring_solver_test.cpp
    triangle_bvh_test.cpp
  LIBS fovea::layouts)
target_compile_definitions(layouts_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The scene part of the project file (runtime/project_scene.cpp) needs the engine's loader.
fovea_add_test(scene_project_tests SOURCES project_scene_test.cpp LIBS fovea::engine)
target_compile_definitions(scene_project_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fovea_add_bench(layouts_bench SOURCES layouts_bench.cpp LIBS fovea::layouts)
