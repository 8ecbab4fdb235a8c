# fovea_explore (alias fovea::explore): the Qt-free core of the explore panel (thesis
# chapter 5, issue #22): signals on a time grid, items, axes and mappings, brush
# expressions and their DOI per item, focused intervals, and the parallel-coordinates
# rasteriser into float accumulation buffers. RGBA buffers out.
add_library(fovea_explore STATIC
  axes.cpp
  brush.cpp
  brush_eval.cpp
  density.cpp
  geometry.cpp
  grid.cpp
  intervals.cpp
  item_table.cpp
  plot_renderer.cpp
  detail/strip_raster.cpp
)
add_library(fovea::explore ALIAS fovea_explore)
target_include_directories(fovea_explore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_explore PUBLIC fovea::models Threads::Threads PRIVATE fmt::fmt)
fovea_target_defaults(fovea_explore)
