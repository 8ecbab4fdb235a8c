# libFuzzer harness for what a control room reads from a broker: Sparkplug B payloads
# through the codec into the group state. A project of its own, built with clang
# (-fsanitize=fuzzer,address,undefined) by run_fuzz.sh, which the main build's ctest
# runs for a few seconds; the main build never needs clang.
cmake_minimum_required(VERSION 3.25)
project(fovea_sparkplug_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fmt REQUIRED)
find_package(Protobuf REQUIRED)

get_filename_component(FOVEA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
# protoc called directly: protobuf_generate places its output by the .proto's path
# relative to this folder, which for a file outside it leads out of the build folder
# (CMake 3.25).
set(FUZZ_PROTO ${FOVEA_ROOT}/adapters/sparkplug/sparkplug_b.proto)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sparkplug_b.pb.cc ${CMAKE_CURRENT_BINARY_DIR}/sparkplug_b.pb.h
  COMMAND protobuf::protoc --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
    -I${FOVEA_ROOT}/adapters/sparkplug ${FUZZ_PROTO}
  DEPENDS ${FUZZ_PROTO})
add_library(fuzz_sparkplug_proto STATIC ${CMAKE_CURRENT_BINARY_DIR}/sparkplug_b.pb.cc)
target_include_directories(fuzz_sparkplug_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(fuzz_sparkplug_proto PUBLIC protobuf::libprotobuf)

add_library(fuzz_sparkplug STATIC
  ${FOVEA_ROOT}/adapters/sparkplug/payload.cpp
  ${FOVEA_ROOT}/adapters/sparkplug/topic.cpp
  ${FOVEA_ROOT}/adapters/sparkplug/group_state.cpp
  ${FOVEA_ROOT}/models/signal_registry.cpp
  ${FOVEA_ROOT}/models/quality.cpp
  ${FOVEA_ROOT}/models/diagnostic.cpp)
target_include_directories(fuzz_sparkplug PUBLIC ${FOVEA_ROOT})
target_compile_options(fuzz_sparkplug PUBLIC -g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_link_libraries(fuzz_sparkplug PUBLIC fmt::fmt fuzz_sparkplug_proto)

add_executable(sparkplug_fuzz sparkplug_fuzz.cpp)
target_compile_options(sparkplug_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(sparkplug_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(sparkplug_fuzz PRIVATE fuzz_sparkplug)
