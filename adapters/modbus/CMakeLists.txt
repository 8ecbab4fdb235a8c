# adapters/modbus: the libmodbus poller and register maps, part of fovea::adapters.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET GLOBAL libmodbus>=3.1.6)  # GLOBAL: the bench links it too

target_sources(fovea_adapters PRIVATE
  config.cpp
  decode.cpp
  health.cpp
  modbus_source.cpp
  register_map.cpp
  write_log.cpp
  detail/client.cpp
)
target_link_libraries(fovea_adapters PRIVATE PkgConfig::LIBMODBUS fmt::fmt)
