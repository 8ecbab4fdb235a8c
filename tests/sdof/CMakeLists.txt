# Semantic depth of field: the model, the box filter and the compositor (Qt-free),
# and the overview panel, board de-emphasis and calibration (Qt), driven by the demo
# vehicle through the engine. Golden images in tests/sdof/golden/ (FOVEA_UPDATE_GOLDEN=1
# rewrites them); every run writes what it drew to <build>/tests/sdof_out/.
find_package(Qt6 REQUIRED COMPONENTS Test)
fovea_add_test(sdof_tests
  SOURCES blur_model_test.cpp box_filter_test.cpp compositor_test.cpp lens_layout_test.cpp overview_test.cpp qt_environment.cpp panel_test.cpp
    project_sdof_test.cpp signal_overview_test.cpp
  LIBS fovea::sdof_panel fovea::engine Qt6::Test)
target_compile_definitions(sdof_tests PRIVATE
  QT_NO_KEYWORDS
  FOVEA_SDOF_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FOVEA_SDOF_OUT="${PROJECT_BINARY_DIR}/tests/sdof_out")

# make bench: the compositor against OpenCV's GaussianBlur and boxFilter (Debian
# libopencv-dev, in the Makefile's BENCH_DEPS); built only where OpenCV is found.
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  fovea_add_bench(sdof_bench SOURCES sdof_bench.cpp LIBS fovea::sdof ${OpenCV_LIBS})
  if(TARGET sdof_bench)
    target_include_directories(sdof_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
elseif(FOVEA_BENCH_PEERS)
  message(FATAL_ERROR "sdof_bench: OpenCV not found; install libopencv-dev (make bench-deps)")
else()
  message(STATUS "sdof_bench: OpenCV not found (apt-get install libopencv-dev), not built")
endif()

# The compositor's phases on the thread pool under ThreadSanitizer (the core only; no
# ifunc variants are built under TSan, see instruments/sdof/detail/simd.h).
set(sdof_core_sources blur_function.cpp box_filter.cpp camera.cpp compositor.cpp depth_of_field.cpp
  detail/box_kernels.cpp detail/composite_plan.cpp detail/pixel_ops.cpp)
list(TRANSFORM sdof_core_sources PREPEND ${PROJECT_SOURCE_DIR}/instruments/sdof/)
fovea_add_tsan_test(sdof_tsan_tests SOURCES compositor_test.cpp box_filter_test.cpp ${sdof_core_sources}
  ${PROJECT_SOURCE_DIR}/models/parallel.cpp)
