# libFuzzer harnesses for the DBC parser and the candump, ASC, TRC, BLF and MDF4 readers. A project of
# its own, built with clang (-fsanitize=fuzzer,address) by run_fuzz.sh, which the main
# build's ctest runs for a few seconds per harness; the main build never needs clang.
cmake_minimum_required(VERSION 3.25)
project(fovea_can_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)

get_filename_component(FOVEA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
add_library(fuzz_can STATIC
  ${FOVEA_ROOT}/adapters/can/asc.cpp
  ${FOVEA_ROOT}/adapters/can/blf.cpp
  ${FOVEA_ROOT}/adapters/can/candump.cpp
  ${FOVEA_ROOT}/adapters/can/log_format.cpp
  ${FOVEA_ROOT}/adapters/can/log_reader.cpp
  ${FOVEA_ROOT}/adapters/can/mdf4.cpp
  ${FOVEA_ROOT}/adapters/can/trc.cpp
  ${FOVEA_ROOT}/adapters/can/dbc_resolve.cpp
  ${FOVEA_ROOT}/adapters/can/decoder.cpp
  ${FOVEA_ROOT}/adapters/can/detail/dbc_lexer.cpp
  ${FOVEA_ROOT}/adapters/can/detail/dbc_parser.cpp
  ${FOVEA_ROOT}/adapters/can/detail/dbc_statements.cpp
  ${FOVEA_ROOT}/adapters/can/detail/byte_source.cpp
  ${FOVEA_ROOT}/adapters/can/detail/inflate.cpp
  ${FOVEA_ROOT}/adapters/can/detail/line_reader.cpp
  ${FOVEA_ROOT}/adapters/can/detail/mdf4_block.cpp
  ${FOVEA_ROOT}/adapters/can/detail/mdf4_stream.cpp
  ${FOVEA_ROOT}/adapters/can/detail/mdf4_structure.cpp
  ${FOVEA_ROOT}/models/diagnostic.cpp)
target_include_directories(fuzz_can PUBLIC ${FOVEA_ROOT})
target_compile_options(fuzz_can PUBLIC -g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_link_libraries(fuzz_can PUBLIC fmt::fmt ZLIB::ZLIB)

foreach(harness dbc candump asc trc blf mdf4)
  add_executable(${harness}_fuzz ${harness}_fuzz.cpp)
  target_compile_options(${harness}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${harness}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${harness}_fuzz PRIVATE fuzz_can)
endforeach()
