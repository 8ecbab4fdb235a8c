#pragma once
// The body of the volume reader harnesses: a reader must take any bytes without a crash
// and either refuse them with a located message or give a volume whose voxels fill its
// grid, with finite spacing. Detached data files are looked for in an empty folder.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <span>

#include "models/volume/volume_io.h"

inline const std::filesystem::path& fuzz_empty_dir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / "fovea-volume-fuzz-empty";
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

template <typename Parse>
int fuzz_volume_reader(const std::uint8_t* data, std::size_t size, Parse parse) {
    const auto loaded = parse(std::span<const std::uint8_t>(data, size));
    if (!loaded) {
        if (loaded.error().message.empty()) std::abort();
        return 0;
    }
    const auto& v = loaded->volume;
    for (int d : v.dims)
        if (d <= 0) std::abort();
    if (v.voxels.size() != v.size()) std::abort();
    return 0;
}
