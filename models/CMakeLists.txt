# fovea::models — process model, scene model, volume model, the thread pool. Depends on
# std and GLM only.
add_library(fovea_models STATIC
  diagnostic.cpp
  parallel.cpp
  process_model.cpp
  quality.cpp
  signal_registry.cpp
  written_path.cpp
  scene/camera.cpp
  scene/mesh.cpp
  scene/obj_loader.cpp
  scene/triangle_bvh.cpp
  volume/volume.cpp
  volume/detail/raw_io.cpp
  volume/label_table.cpp
  volume/metaimage.cpp
  volume/nifti.cpp
  volume/nrrd.cpp
  volume/phantom.cpp
  volume/vtk_legacy.cpp
)
add_library(fovea::models ALIAS fovea_models)
target_include_directories(fovea_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_models PUBLIC glm::glm Threads::Threads)
# zlib inflates .nii.gz, gzip NRRD and compressed MetaImage (volume/).
find_package(ZLIB REQUIRED)
target_link_libraries(fovea_models PRIVATE ZLIB::ZLIB)
fovea_target_defaults(fovea_models)
