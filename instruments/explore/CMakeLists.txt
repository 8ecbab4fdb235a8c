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
  hit_test.cpp
  intervals.cpp
  item_table.cpp
  plot_renderer.cpp
  scatter.cpp
  detail/strip_raster.cpp
)
add_library(fovea::explore ALIAS fovea_explore)
target_include_directories(fovea_explore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_explore PUBLIC fovea::models Threads::Threads PRIVATE fmt::fmt)
fovea_target_defaults(fovea_explore)
# The strip raster's span loops compute every line's span and select 0 for lines outside
# the column; GCC only turns such loops into vector code when float operations may not
# trap. Values are unchanged (IEEE results of each operation; no fast-math reassociation).
set_source_files_properties(detail/strip_raster.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

# fovea_explore_panel: the Qt side of the explore panel: text and the cursor over the
# rasterised plot, the render thread, and the interactive widget.
find_package(Qt6 REQUIRED COMPONENTS Gui Widgets)
add_library(fovea_explore_panel STATIC
  panel/explore_view.cpp
  panel/explore_view_input.cpp
  panel/plot_labels.cpp
  panel/render_worker.cpp
  panel/scatter_view.cpp
)
add_library(fovea::explore_panel ALIAS fovea_explore_panel)
set_target_properties(fovea_explore_panel PROPERTIES AUTOMOC ON)
target_link_libraries(fovea_explore_panel PUBLIC fovea::explore Qt6::Gui Qt6::Widgets
  PRIVATE fmt::fmt)
target_compile_definitions(fovea_explore_panel PUBLIC QT_NO_KEYWORDS)
fovea_target_defaults(fovea_explore_panel)
