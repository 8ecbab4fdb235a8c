# fovea::models — process model, scene model, volume model. Depends on std and GLM only.
add_library(fovea_models STATIC
  diagnostic.cpp
  process_model.cpp
  quality.cpp
  signal_registry.cpp
  scene/camera.cpp
  scene/mesh.cpp
  scene/obj_loader.cpp
)
add_library(fovea::models ALIAS fovea_models)
target_include_directories(fovea_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_models PUBLIC glm::glm Threads::Threads)
fovea_target_defaults(fovea_models)
