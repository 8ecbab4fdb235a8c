// NRRD reader (teem "NRRD0001".."NRRD0005" file format definition): attached or
// detached data ("data file"), raw, ascii and gzip encodings, both byte orders,
// "spacings" or "space directions" with "space origin". Header errors name the line.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "models/volume/detail/raw_io.h"
#include "models/volume/detail/text_header.h"
#include "models/volume/volume_io.h"

namespace fovea::models::volume {

namespace {

std::optional<VoxelType> nrrd_type(std::string t) {
    // The spec lists several spellings of each C type (section "type").
    static const std::map<std::string, VoxelType> kTypes = {
        {"signed char", VoxelType::Int8},
        {"int8", VoxelType::Int8},
        {"int8_t", VoxelType::Int8},
        {"uchar", VoxelType::UInt8},
        {"unsigned char", VoxelType::UInt8},
        {"uint8", VoxelType::UInt8},
        {"uint8_t", VoxelType::UInt8},
        {"short", VoxelType::Int16},
        {"short int", VoxelType::Int16},
        {"signed short", VoxelType::Int16},
        {"signed short int", VoxelType::Int16},
        {"int16", VoxelType::Int16},
        {"int16_t", VoxelType::Int16},
        {"ushort", VoxelType::UInt16},
        {"unsigned short", VoxelType::UInt16},
        {"unsigned short int", VoxelType::UInt16},
        {"uint16", VoxelType::UInt16},
        {"uint16_t", VoxelType::UInt16},
        {"int", VoxelType::Int32},
        {"signed int", VoxelType::Int32},
        {"int32", VoxelType::Int32},
        {"int32_t", VoxelType::Int32},
        {"uint", VoxelType::UInt32},
        {"unsigned int", VoxelType::UInt32},
        {"uint32", VoxelType::UInt32},
        {"uint32_t", VoxelType::UInt32},
        {"float", VoxelType::Float32},
        {"double", VoxelType::Float64}};
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    const auto it = kTypes.find(t);
    return it == kTypes.end() ? std::nullopt : std::optional(it->second);
}

// "(1,0,0) (0,1.5,0) none" -> vectors; nullopt entries for "none".
bool parse_vectors(std::string_view s, std::vector<std::optional<std::array<double, 3>>>& out) {
    std::size_t i = 0;
    while (i < s.size()) {
        if (std::isspace(static_cast<unsigned char>(s[i]))) {
            ++i;
            continue;
        }
        if (s.substr(i, 4) == "none") {
            out.emplace_back(std::nullopt);
            i += 4;
            continue;
        }
        if (s[i] != '(') return false;
        const auto close = s.find(')', i);
        if (close == std::string_view::npos) return false;
        std::string inner(s.substr(i + 1, close - i - 1));
        std::replace(inner.begin(), inner.end(), ',', ' ');
        std::istringstream in(inner);
        std::array<double, 3> v{};
        if (!(in >> v[0] >> v[1] >> v[2])) return false;
        out.emplace_back(v);
        i = close + 1;
    }
    return true;
}

struct NrrdHeader {
    std::optional<VoxelType> type;
    int dimension = 0;
    std::vector<int> sizes;
    std::string encoding = "raw";
    bool big_endian = false;
    bool endian_given = false;
    std::vector<double> spacings;
    std::vector<std::optional<std::array<double, 3>>> directions;
    std::optional<std::array<double, 3>> origin;
    std::string data_file;
    long byte_skip = 0;
    int line_skip = 0;
};

}  // namespace

Expected<LoadedVolume, Diagnostic> parse_nrrd(std::span<const std::uint8_t> bytes,
                                              const std::string& name,
                                              const std::filesystem::path& dir) {
    detail::TextHeader header(bytes);
    auto fail = [&](int line, std::string message) -> Expected<LoadedVolume, Diagnostic> {
        return unexpected(detail::located(name, line, std::move(message)));
    };
    std::string_view magic;
    if (!header.next_line(magic) || !magic.starts_with("NRRD000"))
        return fail(
            1, "not a NRRD file: the first line must be the magic \"NRRD0001\" to \"NRRD0005\"");
    NrrdHeader h;
    std::string_view line;
    int data_file_line = 0, encoding_line = 0;
    while (header.next_line(line)) {
        const int at = header.line_number();
        if (line.empty()) break;  // the blank line ends the header; attached data follows
        if (line.front() == '#') continue;
        const auto kv = line.find(":=");
        const auto colon = line.find(": ");
        if (kv != std::string_view::npos && (colon == std::string_view::npos || kv < colon))
            continue;  // key/value
        if (colon == std::string_view::npos)
            return fail(at, detail::str("expected \"field: value\" but found \"", line, "\""));
        std::string field(line.substr(0, colon));
        std::transform(field.begin(), field.end(), field.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        const std::string value(detail::trim(line.substr(colon + 2)));
        std::istringstream in(value);
        if (field == "type") {
            if (!(h.type = nrrd_type(value)))
                return fail(at, detail::str("unsupported voxel type \"", value, "\""));
        } else if (field == "dimension") {
            if (!(in >> h.dimension) || h.dimension != 3)
                return fail(
                    at, detail::str("dimension ", value, " is not supported (only 3D volumes)"));
        } else if (field == "sizes") {
            int n;
            while (in >> n) h.sizes.push_back(n);
            if (h.sizes.size() != 3 || *std::min_element(h.sizes.begin(), h.sizes.end()) < 1)
                return fail(at,
                            detail::str("sizes \"", value, "\" must be three positive integers"));
        } else if (field == "encoding") {
            h.encoding = value;
            encoding_line = at;
        } else if (field == "endian") {
            if (value != "little" && value != "big")
                return fail(
                    at, detail::str("endian must be \"little\" or \"big\", not \"", value, "\""));
            h.big_endian = value == "big";
            h.endian_given = true;
        } else if (field == "spacings") {
            double s;
            while (in >> s) h.spacings.push_back(s);
            if (h.spacings.size() != 3) return fail(at, "spacings must give three numbers");
        } else if (field == "space directions") {
            if (!parse_vectors(value, h.directions) || h.directions.size() != 3)
                return fail(
                    at, "space directions must be three vectors such as (1,0,0) (0,1,0) (0,0,1)");
        } else if (field == "space origin") {
            std::vector<std::optional<std::array<double, 3>>> o;
            if (!parse_vectors(value, o) || o.size() != 1 || !o[0])
                return fail(at, "space origin must be one vector such as (0,0,0)");
            h.origin = o[0];
        } else if (field == "data file" || field == "datafile") {
            h.data_file = value;
            data_file_line = at;
        } else if (field == "byte skip" || field == "byteskip") {
            if (!(in >> h.byte_skip) || h.byte_skip < -1)
                return fail(at, "byte skip must be -1 or a count of bytes");
        } else if (field == "line skip" || field == "lineskip") {
            if (!(in >> h.line_skip) || h.line_skip < 0)
                return fail(at, "line skip must be a count of lines");
        } else if (field != "content" && field != "space" && field != "space dimension" &&
                   field != "kinds" && field != "centerings" && field != "centers" &&
                   field != "labels" && field != "units" && field != "space units" &&
                   field != "thicknesses" && field != "axis mins" && field != "axismins" &&
                   field != "axis maxs" && field != "axismaxs" && field != "measurement frame" &&
                   field != "sample units" && field != "min" && field != "max" &&
                   field != "old min" && field != "oldmin" && field != "old max" &&
                   field != "oldmax" && field != "number" && field != "block size" &&
                   field != "blocksize") {
            return fail(at, detail::str("unknown NRRD field \"", field, "\""));
        }
    }
    if (!h.type) return fail(header.line_number(), "the header has no \"type\" field");
    if (h.dimension != 3)
        return fail(header.line_number(), "the header has no \"dimension: 3\" field");
    if (h.sizes.size() != 3) return fail(header.line_number(), "the header has no \"sizes\" field");
    if (voxel_bytes(*h.type) > 1 && !h.endian_given && h.encoding != "ascii" &&
        h.encoding != "txt" && h.encoding != "text")
        return fail(header.line_number(), "multi-byte voxels need an \"endian\" field");

    LoadedVolume out;
    Volume& v = out.volume;
    v.source = name;
    v.stored_type = *h.type;
    for (int d = 0; d < 3; ++d)
        v.dims[static_cast<std::size_t>(d)] = h.sizes[static_cast<std::size_t>(d)];
    v.index_to_world = glm::dmat4(1.0);
    if (!h.directions.empty()) {
        for (int d = 0; d < 3; ++d) {
            const auto& dv = h.directions[static_cast<std::size_t>(d)];
            if (!dv)
                return fail(
                    0, "space directions: every axis of a 3D volume needs a vector, not \"none\"");
            for (int r = 0; r < 3; ++r) v.index_to_world[d][r] = (*dv)[static_cast<std::size_t>(r)];
            v.spacing[static_cast<std::size_t>(d)] = std::hypot((*dv)[0], (*dv)[1], (*dv)[2]);
        }
        v.geometry = Geometry::Sform;
    } else {
        for (int d = 0; d < 3; ++d) {
            const double s = h.spacings.empty() ? 1.0 : h.spacings[static_cast<std::size_t>(d)];
            v.spacing[static_cast<std::size_t>(d)] = std::isfinite(s) && s > 0 ? s : 1.0;
            v.index_to_world[d][d] = v.spacing[static_cast<std::size_t>(d)];
        }
    }
    if (h.origin)
        for (int r = 0; r < 3; ++r)
            v.index_to_world[3][r] = (*h.origin)[static_cast<std::size_t>(r)];

    // The data: the rest of this file, or the detached file.
    std::vector<std::uint8_t> detached;
    std::span<const std::uint8_t> payload = bytes.subspan(header.offset());
    std::string data_name = name;
    if (!h.data_file.empty()) {
        if (h.data_file.starts_with("LIST") || h.data_file.find('%') != std::string::npos)
            return fail(
                data_file_line,
                "multi-file data (\"data file: LIST\" or a format string) is not supported");
        std::filesystem::path p;
        std::string why;
        if (!detail::read_detached(dir, h.data_file, p, detached, why))
            return fail(data_file_line, detail::str("data file \"", p.string(), "\": ", why));
        payload = detached;
        data_name = p.string();
        // Line skip applies to the data file before decoding.
        for (int i = 0; i < h.line_skip; ++i) {
            const auto nl = std::find(payload.begin(), payload.end(), std::uint8_t{10});
            if (nl == payload.end())
                return fail(data_file_line, "line skip runs past the end of the data file");
            payload = payload.subspan(static_cast<std::size_t>(nl - payload.begin()) + 1);
        }
    }
    const std::size_t count = v.size(), need = count * voxel_bytes(*h.type);
    std::vector<std::uint8_t> inflated;
    if (h.encoding == "gzip" || h.encoding == "gz") {
        std::string why;
        if (!detail::inflate_all(payload, inflated, why))
            return fail(encoding_line, detail::str("gzip data in ", data_name, ": ", why));
        payload = inflated;
    } else if (h.encoding == "ascii" || h.encoding == "txt" || h.encoding == "text") {
        v.voxels.reserve(count);
        const char* p = reinterpret_cast<const char*>(payload.data());
        const char* end = p + payload.size();
        while (v.voxels.size() < count) {
            while (p < end && (std::isspace(static_cast<unsigned char>(*p)) || *p == ',')) ++p;
            if (p >= end) break;
            double x = 0;
            const auto r = std::from_chars(p, end, x);
            if (r.ec != std::errc())
                return fail(encoding_line, detail::str("ascii data: not a number after ",
                                                       v.voxels.size(), " values"));
            v.voxels.push_back(static_cast<float>(x));
            p = r.ptr;
        }
        if (v.voxels.size() < count)
            return fail(encoding_line, detail::str("ascii data holds ", v.voxels.size(),
                                                   " values, expected ", count));
        return out;
    } else if (h.encoding != "raw") {
        return fail(encoding_line, detail::str("encoding \"", h.encoding,
                                               "\" is not supported (raw, gzip, ascii)"));
    }
    // byte skip -1: the data are the last bytes of the (decoded) file.
    const std::size_t skip = h.byte_skip == -1
                                 ? (payload.size() >= need ? payload.size() - need : 0)
                                 : static_cast<std::size_t>(h.byte_skip);
    if (payload.size() < skip + need)
        return fail(
            0, detail::str(data_name, " is too short: ", v.dims[0], "x", v.dims[1], "x", v.dims[2],
                           " ", to_string(*h.type), " voxels need ", need, " bytes after skipping ",
                           skip, " but there are ", payload.size()));
    v.voxels.resize(count);
    detail::decode_voxels(payload.data() + skip, count, *h.type, h.big_endian, v.voxels.data());
    return out;
}

}  // namespace fovea::models::volume
