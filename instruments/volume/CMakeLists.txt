# fovea_volume: the Qt-free two-level volume renderer (thesis chapters 2-3): prepared
# volumes with gradients and bricks, per-object local modes, global compositing,
# clipping, focus+context styles, PNG files (libpng). RGBA buffers in, RGBA buffers out.
find_package(PNG REQUIRED)
add_library(fovea_volume STATIC
  focus_context.cpp
  volume_source.cpp
  png.cpp
  render_volume.cpp
  renderer.cpp
  detail/local_modes.cpp
  detail/ray_caster.cpp
  detail/ray_spans.cpp
)
add_library(fovea::volume ALIAS fovea_volume)
target_include_directories(fovea_volume PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fovea_volume PUBLIC fovea::models glm::glm Threads::Threads PRIVATE PNG::PNG)
fovea_target_defaults(fovea_volume)
# The ray caster reads neither errno nor floating-point exception flags, so GCC may keep
# std::sqrt to one instruction and turn more float branches into selects (2% faster;
# the images are byte-identical). Source properties: both builds below get them.
set_source_files_properties(detail/ray_caster.cpp detail/local_modes.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# On x86-64 the ray caster is compiled a second time for x86-64-v3 (AVX2, FMA, BMI2) in
# its own namespace, and render() takes it where the CPU has those (detail/isa.h). The
# objects must define nothing outside that namespace, or the linker could hand baseline
# code an AVX2 copy of an inline function: checked at every build. GCC 12 or later, whose
# __builtin_cpu_supports knows the ISA levels.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  add_library(fovea_volume_x86_64_v3 OBJECT detail/ray_caster.cpp detail/local_modes.cpp)
  target_link_libraries(fovea_volume_x86_64_v3 PRIVATE fovea::models glm::glm)
  target_include_directories(fovea_volume_x86_64_v3 PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fovea_volume_x86_64_v3 PRIVATE -march=x86-64-v3)
  target_compile_definitions(fovea_volume_x86_64_v3 PRIVATE FOVEA_VOLUME_X86_64_V3)
  fovea_target_defaults(fovea_volume_x86_64_v3)
  set(checked ${CMAKE_CURRENT_BINARY_DIR}/x86_64_v3_symbols.checked)
  add_custom_command(OUTPUT ${checked}
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:fovea_volume_x86_64_v3>"
      -DNAMESPACE=fovea::instruments::volume::detail::x86_64_v3 -DSTAMP=${checked}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake
    DEPENDS $<TARGET_OBJECTS:fovea_volume_x86_64_v3> check_isa_symbols.cmake
    VERBATIM)
  add_custom_target(fovea_volume_x86_64_v3_symbols DEPENDS ${checked})
  target_sources(fovea_volume PRIVATE $<TARGET_OBJECTS:fovea_volume_x86_64_v3>)
  target_compile_definitions(fovea_volume PRIVATE FOVEA_VOLUME_HAVE_X86_64_V3)
  add_dependencies(fovea_volume fovea_volume_x86_64_v3_symbols)
endif()

# fovea_volume_panel: the dockable Qt panel around the core (orbit, zoom, preview while
# dragging, per-object style editor, focus+context animation).
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets)
add_library(fovea_volume_panel STATIC panel/volume_panel.cpp panel/volume_panel.h)
add_library(fovea::volume_panel ALIAS fovea_volume_panel)
set_target_properties(fovea_volume_panel PROPERTIES AUTOMOC ON)
target_link_libraries(fovea_volume_panel PUBLIC fovea::volume Qt6::Widgets)
target_compile_definitions(fovea_volume_panel PRIVATE QT_NO_KEYWORDS)
fovea_target_defaults(fovea_volume_panel)
