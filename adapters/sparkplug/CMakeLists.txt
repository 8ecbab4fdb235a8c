# adapters/sparkplug: Sparkplug B over MQTT (libmosquitto, protobuf), part of fovea::adapters.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMOSQUITTO REQUIRED IMPORTED_TARGET GLOBAL libmosquitto>=2.0)
find_package(Protobuf REQUIRED)  # libprotobuf-dev, protobuf-compiler
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev: the STATE message's JSON
find_package(ZLIB REQUIRED)  # zlib1g-dev: the CRC-32 of the store-and-forward buffer's records

# The payload schema compiled by protoc into a library of its own: generated code is not
# held to our warning flags.
add_library(fovea_sparkplug_proto STATIC sparkplug_b.proto)
protobuf_generate(TARGET fovea_sparkplug_proto LANGUAGE cpp)
target_include_directories(fovea_sparkplug_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(fovea_sparkplug_proto PUBLIC protobuf::libprotobuf)
set_target_properties(fovea_sparkplug_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

target_sources(fovea_adapters PRIVATE
  broker_source.cpp
  disk_buffer.cpp
  edge_publisher.cpp
  group_state.cpp
  host_state.cpp
  mqtt_client.cpp
  payload.cpp
  topic.cpp
)
target_link_libraries(fovea_adapters PRIVATE fovea_sparkplug_proto PkgConfig::LIBMOSQUITTO
  nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)
