# Volume model loaders, the two-level renderer (numeric checks and golden images of
# the engine phantom) and focus+context styles.
find_package(ZLIB REQUIRED)  # the NRRD tests write gzip data
fovea_add_test(volume_tests
  SOURCES loaders_test.cpp renderer_test.cpp golden_test.cpp focus_context_test.cpp
  LIBS fovea::volume fovea::models ZLIB::ZLIB)
