# fovea_volume: the Qt-free two-level volume renderer (volume issue).
