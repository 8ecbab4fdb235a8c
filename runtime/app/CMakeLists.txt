# The `fovea` executable: command line now, the Qt window once the application lands.
add_executable(fovea
  main.cpp
  cli.cpp
  cmd_check.cpp
  cmd_run.cpp
)
target_link_libraries(fovea PRIVATE fovea::engine)
target_compile_definitions(fovea PRIVATE
  FOVEA_VERSION="${PROJECT_VERSION}"
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fovea_target_defaults(fovea)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/demo/ DESTINATION share/fovea/demo)
