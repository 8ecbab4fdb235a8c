# fovea::instruments — instrument kinds, LOD trees and their painting (Qt), plus the
# renderers in volume/ and sdof/: Qt-free cores (fovea_volume, fovea_sdof; RGBA
# buffers in, RGBA buffers out) with thin Qt panels in fovea_instruments.
add_subdirectory(volume)
add_subdirectory(sdof)
add_subdirectory(explore)
# fovea_instruments (alias fovea::instruments): the instrument kinds, LOD trees and
# their painting. spec.h and frame.h are Qt-free (the project loader includes spec.h).
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets)
add_library(fovea_instruments STATIC
  instrument.cpp
  label_layout.cpp
  lod_tree.cpp
  scale.cpp
  style.cpp
  detail/paint_bar.cpp
  detail/paint_common.cpp
  detail/paint_gauge.cpp
  detail/paint_overlays.cpp
  detail/paint_simple.cpp
  detail/paint_trace.cpp
  detail/glyphs.cpp
  detail/sprites.cpp
)
add_library(fovea::instruments ALIAS fovea_instruments)
target_link_libraries(fovea_instruments PUBLIC fovea::models Qt6::Core Qt6::Gui Qt6::Widgets PRIVATE fmt::fmt)
target_compile_definitions(fovea_instruments PRIVATE QT_NO_KEYWORDS)
fovea_target_defaults(fovea_instruments)
