# fovea::layouts — LOD budget, 3D anchoring, annealed spring solver, focus geometry,
# layout JSON. Depends on fovea::models and GLM only (no Qt).
add_library(fovea_layouts STATIC
  anchoring.cpp
  board_layout.cpp
  focus.cpp
  layout_json.cpp
  lod_budget.cpp
  spring_solver.cpp
  detail/neighbour_grid.cpp
)
add_library(fovea::layouts ALIAS fovea_layouts)
target_link_libraries(fovea_layouts PUBLIC fovea::models glm::glm)
fovea_target_defaults(fovea_layouts)
