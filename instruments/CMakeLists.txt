# fovea::instruments — instrument kinds, LOD trees and their painting (Qt), plus the
# renderers in volume/ and sdof/: Qt-free cores (fovea_volume, fovea_sdof; RGBA
# buffers in, RGBA buffers out) with thin Qt panels in fovea_instruments.
add_subdirectory(volume)
add_subdirectory(sdof)
# fovea_instruments (alias fovea::instruments) is defined here by the instruments issue.
