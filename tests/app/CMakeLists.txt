# The alarm banner and the alarm list (offscreen QTest) on the demo scenario, linked
# with their own library (runtime/app: fovea_alarm_ui), not the whole application.
find_package(Qt6 REQUIRED COMPONENTS Widgets Test)
fovea_add_test(alarm_ui_tests
  SOURCES alarm_banner_test.cpp alarm_list_test.cpp session_view_test.cpp
  LIBS fovea_alarm_ui Qt6::Test)
target_include_directories(alarm_ui_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(alarm_ui_tests PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The replay window and its timeline on a log of the demo scenario (offscreen).
fovea_add_test(replay_window_tests SOURCES replay_window_test.cpp LIBS fovea_app Qt6::Test TIMEOUT 300)
target_include_directories(replay_window_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(replay_window_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(replay_window_tests fovea)

# The replay window's Explore dock (offscreen) on canboat's NMEA 2000 log: the headless
# items, the timeline's intervals and jumps, the board's DOI from the brush.
fovea_add_test(replay_explore_tests SOURCES replay_explore_test.cpp LIBS fovea_app Qt6::Test TIMEOUT 300)
target_include_directories(replay_explore_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(replay_explore_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(replay_explore_tests fovea)

# The widgets cannot reach the engine: their sources are compiled with
# FOVEA_SESSION_VIEW_ONLY (runtime/app/CMakeLists.txt), under which these headers stop
# the build. Each test passes only when the compiler prints that very #error.
foreach(_engine_header runtime/engine.h runtime/alarms/alarm_engine.h)
  string(MAKE_C_IDENTIFIER ${_engine_header} _name)
  add_test(NAME widgets_cannot_include_${_name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -Wfatal-errors -DFOVEA_SESSION_VIEW_ONLY
      -I${PROJECT_SOURCE_DIR} -x c++ ${PROJECT_SOURCE_DIR}/${_engine_header})
  set_tests_properties(widgets_cannot_include_${_name} PROPERTIES
    PASS_REGULAR_EXPRESSION "widgets read a session through runtime/session_view.h")
endforeach()

# `fovea explore --window` (offscreen): brushes listed, drawn, jumped between and saved.
fovea_add_test(explore_window_tests SOURCES explore_window_test.cpp LIBS fovea_app Qt6::Test)
target_include_directories(explore_window_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(explore_window_tests PRIVATE
  FOVEA_EXPLORE_OUT="${PROJECT_BINARY_DIR}/tests/explore_out")
