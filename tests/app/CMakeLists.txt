# The alarm banner and the alarm list (offscreen QTest) on the demo scenario. The
# widgets' sources are compiled in (they need only the engine, Qt Widgets and the
# palette), so this test does not wait for the whole application to build.
find_package(Qt6 REQUIRED COMPONENTS Widgets Test)
set(_alarm_ui_sources alarm_banner.cpp alarm_feed.cpp alarm_list.cpp alarm_style.cpp alarm_table.cpp palette.cpp)
list(TRANSFORM _alarm_ui_sources PREPEND ${PROJECT_SOURCE_DIR}/runtime/app/gui/)
fovea_add_test(alarm_ui_tests
  SOURCES alarm_banner_test.cpp alarm_list_test.cpp ${_alarm_ui_sources}
  LIBS fovea::engine Qt6::Widgets Qt6::Test)
set_target_properties(alarm_ui_tests PROPERTIES AUTOMOC ON)
target_include_directories(alarm_ui_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(alarm_ui_tests PRIVATE QT_NO_KEYWORDS
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The replay window and its timeline on a log of the demo scenario (offscreen).
fovea_add_test(replay_window_tests SOURCES replay_window_test.cpp LIBS fovea_app Qt6::Test TIMEOUT 300)
target_include_directories(replay_window_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(replay_window_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BINARY_DIR="${PROJECT_BINARY_DIR}" FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(replay_window_tests fovea)
