# fovea_sdof: the Qt-free semantic depth of field compositor (SDOF issue).
