// Legacy VTK reader ("VTK File Formats", VTK User's Guide): DATASET STRUCTURED_POINTS
// with DIMENSIONS, SPACING (or ASPECT_RATIO), ORIGIN, POINT_DATA and one SCALARS
// array, ASCII or BINARY (binary legacy data are big-endian). Errors name the line.

#include <algorithm>
#include <charconv>
#include <map>
#include <sstream>

#include "models/volume/detail/raw_io.h"
#include "models/volume/detail/text_header.h"
#include "models/volume/volume_io.h"

namespace fovea::models::volume {

namespace {

std::optional<VoxelType> vtk_type(const std::string& t) {
    static const std::map<std::string, VoxelType> kTypes = {
        {"unsigned_char", VoxelType::UInt8},   {"char", VoxelType::Int8},
        {"unsigned_short", VoxelType::UInt16}, {"short", VoxelType::Int16},
        {"unsigned_int", VoxelType::UInt32},   {"int", VoxelType::Int32},
        {"float", VoxelType::Float32},         {"double", VoxelType::Float64}};
    const auto it = kTypes.find(t);
    return it == kTypes.end() ? std::nullopt : std::optional(it->second);
}

}  // namespace

Expected<LoadedVolume, Diagnostic> parse_vtk_legacy(std::span<const std::uint8_t> bytes,
                                                    const std::string& name) {
    auto fail = [&](int line, std::string message) -> Expected<LoadedVolume, Diagnostic> {
        return unexpected(detail::located(name, line, std::move(message)));
    };
    detail::TextHeader header(bytes);
    std::string_view line;
    if (!header.next_line(line) || !line.starts_with("# vtk DataFile Version"))
        return fail(1,
                    "not a legacy VTK file: the first line must be \"# vtk DataFile Version x.x\"");
    if (!header.next_line(line)) return fail(2, "the file ends before its title line");
    // Blank lines may separate the header lines (ironProt.vtk has them).
    auto next_nonblank = [&](std::string_view& l) {
        while (header.next_line(l))
            if (!l.empty()) return true;
        return false;
    };
    if (!next_nonblank(line) || (line != "ASCII" && line != "BINARY"))
        return fail(header.line_number(), "the line after the title must be ASCII or BINARY");
    const bool binary = line == "BINARY";
    if (!next_nonblank(line)) return fail(header.line_number(), "the file ends before DATASET");
    if (line != "DATASET STRUCTURED_POINTS")
        return fail(header.line_number(),
                    detail::str("only DATASET STRUCTURED_POINTS is supported, not \"", line, "\""));
    LoadedVolume out;
    Volume& v = out.volume;
    v.source = name;
    std::array<double, 3> origin{};
    bool have_dims = false;
    std::optional<VoxelType> type;
    std::size_t points = 0;
    while (header.next_line(line)) {
        const int at = header.line_number();
        if (line.empty()) continue;
        std::istringstream in{std::string(line)};
        std::string word;
        in >> word;
        if (word == "DIMENSIONS") {
            if (!(in >> v.dims[0] >> v.dims[1] >> v.dims[2]) ||
                std::min({v.dims[0], v.dims[1], v.dims[2]}) < 1)
                return fail(at, "DIMENSIONS must be three positive integers");
            have_dims = true;
        } else if (word == "SPACING" || word == "ASPECT_RATIO") {
            if (!(in >> v.spacing[0] >> v.spacing[1] >> v.spacing[2]))
                return fail(at, word + " must be three numbers");
            for (double& s : v.spacing)
                if (!(s > 0)) s = 1.0;
        } else if (word == "ORIGIN") {
            if (!(in >> origin[0] >> origin[1] >> origin[2]))
                return fail(at, "ORIGIN must be three numbers");
        } else if (word == "POINT_DATA") {
            if (!(in >> points)) return fail(at, "POINT_DATA must give the number of points");
        } else if (word == "SCALARS") {
            std::string array_name, t;
            int components = 1;
            in >> array_name >> t;
            if (in >> components && components != 1)
                return fail(at, "only one scalar component is supported");
            if (!(type = vtk_type(t)))
                return fail(at, detail::str("unsupported SCALARS type \"", t, "\""));
        } else if (word == "LOOKUP_TABLE") {
            break;  // the data follow this line
        } else {
            return fail(at, detail::str("unexpected \"", word, "\" in a STRUCTURED_POINTS header"));
        }
    }
    if (!have_dims) return fail(header.line_number(), "the header has no DIMENSIONS");
    if (!type) return fail(header.line_number(), "the header has no SCALARS line");
    if (points != v.size())
        return fail(header.line_number(),
                    detail::str("POINT_DATA ", points, " does not match DIMENSIONS ", v.dims[0],
                                "x", v.dims[1], "x", v.dims[2]));
    v.stored_type = *type;
    v.index_to_world = glm::dmat4(1.0);
    for (int d = 0; d < 3; ++d) {
        v.index_to_world[d][d] = v.spacing[static_cast<std::size_t>(d)];
        v.index_to_world[3][d] = origin[static_cast<std::size_t>(d)];
    }
    const std::size_t count = v.size(), start = header.offset();
    v.voxels.resize(count);
    if (binary) {
        const std::size_t need = count * voxel_bytes(*type);
        if (bytes.size() < start + need)
            return fail(header.line_number(),
                        detail::str("binary data from byte ", start, " need ", need,
                                    " bytes but the file has ", bytes.size() - start));
        detail::decode_voxels(bytes.data() + start, count, *type, /*big_endian=*/true,
                              v.voxels.data());
        return out;
    }
    const char* p = reinterpret_cast<const char*>(bytes.data()) + start;
    const char* end = reinterpret_cast<const char*>(bytes.data()) + bytes.size();
    for (std::size_t i = 0; i < count; ++i) {
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        double x = 0;
        const auto r = std::from_chars(p, end, x);
        if (r.ec != std::errc())
            return fail(header.line_number(),
                        detail::str("ASCII data hold ", i, " values, expected ", count));
        v.voxels[i] = static_cast<float>(x);
        p = r.ptr;
    }
    return out;
}

}  // namespace fovea::models::volume
