# fovea::adapters — I/O only: read frames or registers, decode, push Samples to a sink.
add_library(fovea_adapters STATIC
  source.cpp
  sim/demo_vehicle.cpp
  sim/sim_source.cpp
  can/asc.cpp
  can/candump.cpp
  can/log_reader.cpp
  can/frame_csv.cpp
  can/dbc_resolve.cpp
  can/decoder.cpp
  can/detail/dbc_lexer.cpp
  can/detail/dbc_parser.cpp
  can/detail/line_reader.cpp
  can/bus_state.cpp
  can/recorder.cpp
  can/socketcan_source.cpp
  can/detail/can_socket.cpp
)
add_library(fovea::adapters ALIAS fovea_adapters)
target_link_libraries(fovea_adapters PUBLIC fovea::models Boost::headers Threads::Threads)
# fmt: located messages of the DBC parser.
target_link_libraries(fovea_adapters PRIVATE fmt::fmt)
fovea_target_defaults(fovea_adapters)
add_subdirectory(modbus)
