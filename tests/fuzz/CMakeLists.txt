# libFuzzer harnesses, one per parser of untrusted input: the DBC parser, the candump, ASC,
# TRC, BLF and MDF4 log readers, Sparkplug B payloads, project files, the OBJ model reader, the NIfTI,
# NRRD, MetaImage and legacy VTK volume readers, and the Modbus register map and decoding.
# A project of its own, built with clang (-fsanitize=fuzzer,address,undefined) by
# run_fuzz.sh; the main build never needs clang. targets.tsv lists the harnesses.
cmake_minimum_required(VERSION 3.25)
project(fovea_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Protobuf REQUIRED)
find_package(glm REQUIRED)

get_filename_component(FOVEA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(FUZZ_FLAGS -g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)

function(fuzz_library name)
  list(TRANSFORM ARGN PREPEND ${FOVEA_ROOT}/)
  add_library(${name} STATIC ${ARGN} ${FOVEA_ROOT}/models/diagnostic.cpp)
  target_include_directories(${name} PUBLIC ${FOVEA_ROOT})
  target_compile_options(${name} PUBLIC ${FUZZ_FLAGS})
  target_link_libraries(${name} PUBLIC fmt::fmt)
endfunction()

fuzz_library(fuzz_can
  adapters/can/asc.cpp adapters/can/blf.cpp adapters/can/candump.cpp
  adapters/can/log_format.cpp adapters/can/log_reader.cpp adapters/can/mdf4.cpp
  adapters/can/mdf4_resume.cpp
  adapters/can/trc.cpp adapters/can/dbc_resolve.cpp adapters/can/decoder.cpp
  adapters/can/detail/dbc_lexer.cpp adapters/can/detail/dbc_parser.cpp
  adapters/can/detail/dbc_statements.cpp adapters/can/detail/byte_source.cpp
  adapters/can/detail/inflate.cpp adapters/can/detail/line_reader.cpp
  adapters/can/detail/mdf4_block.cpp adapters/can/detail/mdf4_stream.cpp
  adapters/can/detail/mdf4_structure.cpp)
target_link_libraries(fuzz_can PUBLIC ZLIB::ZLIB)

fuzz_library(fuzz_models
  models/scene/mesh.cpp models/scene/obj_loader.cpp models/volume/volume.cpp
  models/volume/detail/raw_io.cpp models/volume/label_table.cpp models/volume/metaimage.cpp
  models/volume/nifti.cpp models/volume/nrrd.cpp models/volume/vtk_legacy.cpp
  models/written_path.cpp)
target_link_libraries(fuzz_models PUBLIC ZLIB::ZLIB glm::glm)

fuzz_library(fuzz_modbus adapters/modbus/config.cpp adapters/modbus/decode.cpp
  adapters/modbus/register_map.cpp)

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
fuzz_library(fuzz_sparkplug adapters/sparkplug/payload.cpp adapters/sparkplug/topic.cpp
  adapters/sparkplug/group_state.cpp models/signal_registry.cpp models/quality.cpp)
target_link_libraries(fuzz_sparkplug PUBLIC fuzz_sparkplug_proto)

function(fuzz_harness name library)
  add_executable(${name}_fuzz harness/${name}_fuzz.cpp)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name}_fuzz PRIVATE ${library})
endfunction()

foreach(name dbc candump asc trc blf mdf4)
  fuzz_harness(${name} fuzz_can)
endforeach()
foreach(name obj nifti nrrd metaimage vtk)
  fuzz_harness(${name} fuzz_models)
endforeach()
fuzz_harness(modbus fuzz_modbus)
fuzz_harness(sparkplug fuzz_sparkplug)

# The project file: toml++ parses it, and Fovea's own checks (sections, keys, values,
# names, register maps, alarms, brushes) and the writer run on what it gives.
find_package(tomlplusplus REQUIRED)
fuzz_library(fuzz_project
  runtime/project_alarms.cpp runtime/project_brushes.cpp runtime/project_buses.cpp
  runtime/project_devices.cpp runtime/project_doi.cpp runtime/project_groups.cpp
  runtime/project_loader.cpp runtime/project_record.cpp runtime/project_scene.cpp
  runtime/project_sdof.cpp runtime/project_signals.cpp runtime/project_views.cpp
  runtime/project_volume.cpp
  runtime/project_writer.cpp runtime/project_writer_board.cpp runtime/project_writer_devices.cpp
  runtime/detail/toml_reader.cpp runtime/detail/toml_writer.cpp runtime/byte_size.cpp runtime/duration.cpp
  runtime/atomic_file.cpp
  runtime/alarms/names.cpp adapters/sparkplug/topic.cpp adapters/sparkplug/mqtt_client.cpp
  instruments/explore/brush.cpp models/scene/camera.cpp)
# mqtt_client.cpp holds the broker URL parser; libmosquitto is linked, never started.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
target_link_libraries(fuzz_project PUBLIC fuzz_models fuzz_modbus tomlplusplus::tomlplusplus
  PkgConfig::MOSQUITTO)
fuzz_harness(project fuzz_project)
