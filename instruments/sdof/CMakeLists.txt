# fovea_sdof: the Qt-free semantic depth of field core (thesis chapter 6): relevance to
# blur, animation and auto-focus, the generalised box filter and the multithreaded
# compositor. RGBA buffers in, RGBA buffers out.
add_library(fovea_sdof STATIC
  blur_function.cpp
  box_filter.cpp
  camera.cpp
  compositor.cpp
  depth_of_field.cpp
  detail/box_kernels.cpp
  detail/composite_plan.cpp
  detail/pixel_ops.cpp
  detail/worker_pool.cpp
)
add_library(fovea::sdof ALIAS fovea_sdof)
target_include_directories(fovea_sdof PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_sdof PUBLIC Threads::Threads)
fovea_target_defaults(fovea_sdof)
