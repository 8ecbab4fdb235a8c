# Volume model loaders, the two-level renderer (numeric checks and golden images of
# the engine phantom) and focus+context styles.
find_package(ZLIB REQUIRED)  # the NRRD tests write gzip data
find_package(PNG REQUIRED)   # the PNG tests write a 16-bit file
find_package(Qt6 REQUIRED COMPONENTS Test)
fovea_add_test(volume_tests
  SOURCES loaders_test.cpp png_test.cpp renderer_test.cpp golden_test.cpp focus_context_test.cpp panel_test.cpp project_volume_test.cpp
  LIBS fovea::volume fovea::volume_panel fovea::models fovea::engine ZLIB::ZLIB PNG::PNG Qt6::Test)
target_compile_definitions(volume_tests PRIVATE QT_NO_KEYWORDS)  # FocusContext::signals()

# Benchmark (make bench): ours per mode against no skipping, and against VTK's CPU ray
# cast mapper when VTK is installed (Debian libvtk9-dev, a bench-only dependency).
fovea_add_bench(volume_bench SOURCES volume_bench.cpp LIBS fovea::volume)
if(TARGET volume_bench)
  # Debian's VTK 9.1 package config names MPI::MPI_C without finding MPI; an empty
  # stand-in is enough for the modules used here.
  find_package(MPI QUIET COMPONENTS C)
  if(NOT TARGET MPI::MPI_C)
    add_library(MPI::MPI_C INTERFACE IMPORTED)
  endif()
  find_package(VTK 9 QUIET COMPONENTS RenderingVolume RenderingVolumeOpenGL2 RenderingOpenGL2 CommonCore
               CommonDataModel InteractionStyle)
  if(VTK_FOUND)
    target_sources(volume_bench PRIVATE vtk_peer.cpp)
    target_link_libraries(volume_bench PRIVATE ${VTK_LIBRARIES})
    target_compile_definitions(volume_bench PRIVATE FOVEA_HAVE_VTK)
    vtk_module_autoinit(TARGETS volume_bench MODULES ${VTK_LIBRARIES})
  elseif(FOVEA_BENCH_PEERS)
    message(FATAL_ERROR "volume_bench: VTK 9 not found; install libvtk9-dev (make bench-deps)")
  else()
    message(STATUS "volume_bench: VTK not found, no side-by-side with vtkFixedPointVolumeRayCastMapper")
  endif()
endif()

# `fovea volume` end to end: a render that must succeed, usage and input errors that
# must fail with their exit codes (2: usage, 1: input).
if(TARGET fovea)
  add_test(NAME volume_cli_renders
    COMMAND fovea volume phantom:32 --style *=surface --style coolant_channels=contour --global dvr
            --size 64x48 --clip x>0.6 --clip-style mip --out ${CMAKE_CURRENT_BINARY_DIR}/volume_cli.png)
  add_test(NAME volume_cli_unknown_object COMMAND fovea volume phantom:32 --style pistons=mip --out x.png)
  set_tests_properties(volume_cli_unknown_object PROPERTIES PASS_REGULAR_EXPRESSION "no object 'pistons'")
  add_test(NAME volume_cli_bad_file COMMAND fovea volume ${PROJECT_SOURCE_DIR}/tests/data/volume/PROVENANCE.md --out x.png)
  set_tests_properties(volume_cli_bad_file PROPERTIES PASS_REGULAR_EXPRESSION "unknown volume format")
endif()
