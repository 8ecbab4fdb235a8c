# fovea::adapters — I/O only: read frames or registers, decode, push Samples to a sink.
add_library(fovea_adapters STATIC
  source_status.cpp
  sim/demo_vehicle.cpp
  sim/sim_source.cpp
  can/asc.cpp
  can/blf.cpp
  can/blf_writer.cpp
  can/candump.cpp
  can/log_format.cpp
  can/log_index.cpp
  can/log_index_file.cpp
  can/log_reader.cpp
  can/log_writer.cpp
  can/mdf4.cpp
  can/mdf4_resume.cpp
  can/trc.cpp
  can/frame_csv.cpp
  can/dbc_resolve.cpp
  can/decoder.cpp
  can/encoder.cpp
  can/bus_signals.cpp
  can/log_source.cpp
  replay/pacer.cpp
  replay/sample_log_format.cpp
  replay/sample_log_source.cpp
  replay/sample_log_writer.cpp
  sim/demo_can.cpp
  can/detail/dbc_lexer.cpp
  can/detail/dbc_parser.cpp
  can/detail/dbc_statements.cpp
  can/detail/byte_source.cpp
  can/detail/inflate.cpp
  can/detail/line_reader.cpp
  can/detail/mdf4_block.cpp
  can/detail/mdf4_stream.cpp
  can/detail/mdf4_structure.cpp
  can/bus_state.cpp
  can/recorder.cpp
  can/socketcan_source.cpp
  can/detail/can_socket.cpp
)
add_library(fovea::adapters ALIAS fovea_adapters)
target_link_libraries(fovea_adapters PUBLIC fovea::models Boost::headers Threads::Threads)
# fmt: located messages of the DBC parser; sample logs are written into fmt buffers.
target_link_libraries(fovea_adapters PUBLIC fmt::fmt)
# zlib: BLF log containers and MDF4 DZ blocks are deflate streams.
find_package(ZLIB REQUIRED)
target_link_libraries(fovea_adapters PRIVATE ZLIB::ZLIB)
fovea_target_defaults(fovea_adapters)
add_subdirectory(modbus)
add_subdirectory(sparkplug)

# The demo DBC, built into the library so the simulator needs no file at run time.
set(FOVEA_DEMO_DBC ${PROJECT_SOURCE_DIR}/models/demo/demo.dbc)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${FOVEA_DEMO_DBC})
file(READ ${FOVEA_DEMO_DBC} FOVEA_DEMO_DBC_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/demo_dbc_text.cpp.new
  "// Generated from models/demo/demo.dbc by adapters/CMakeLists.txt.\n"
  "#include \"adapters/sim/demo_can.h\"\n"
  "std::string_view fovea::adapters::sim::demo_dbc_text() {\n"
  "    return R\"fovea_dbc(${FOVEA_DEMO_DBC_TEXT})fovea_dbc\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/demo_dbc_text.cpp.new ${CMAKE_CURRENT_BINARY_DIR}/demo_dbc_text.cpp COPYONLY)
target_sources(fovea_adapters PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/demo_dbc_text.cpp)
