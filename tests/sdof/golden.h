#pragma once
// Golden images of the SDOF panel: tests/sdof/golden/<name>.png, compared by the
// stricter kSdofTolerance of tests/support/golden_policy.h (FOVEA_UPDATE_GOLDEN=1
// rewrites them instead); every render is also written to <build>/tests/sdof_out/<name>.png
// for a person to look at. The suite's QApplication is made in qt_environment.cpp.

#include <filesystem>
#include <string>

#include "tests/support/golden.h"

#define EXPECT_SDOF_GOLDEN(name, image)                                                     \
    EXPECT_GOLDEN_IMAGE(                                                                    \
        image,                                                                              \
        {.golden = std::filesystem::path(FOVEA_SDOF_GOLDEN) / (std::string(name) + ".png"), \
         .shown = std::filesystem::path(FOVEA_SDOF_OUT) / (std::string(name) + ".png")},    \
        ::fovea::testing::kSdofTolerance)
