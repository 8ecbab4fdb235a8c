// MetaImage reader (ITK MetaIO): "Key = Value" lines ending with ElementDataFile,
// which names the data file beside the header (.mhd) or says LOCAL (data follow the
// header, .mha). CompressedData = True means zlib. Errors name the header line.

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "models/volume/detail/raw_io.h"
#include "models/volume/detail/text_header.h"
#include "models/volume/volume_io.h"

namespace fovea::models::volume {

namespace {

std::optional<VoxelType> met_type(const std::string& t) {
    static const std::map<std::string, VoxelType> kTypes = {
        {"MET_UCHAR", VoxelType::UInt8},   {"MET_CHAR", VoxelType::Int8},
        {"MET_USHORT", VoxelType::UInt16}, {"MET_SHORT", VoxelType::Int16},
        {"MET_UINT", VoxelType::UInt32},   {"MET_INT", VoxelType::Int32},
        {"MET_FLOAT", VoxelType::Float32}, {"MET_DOUBLE", VoxelType::Float64}};
    const auto it = kTypes.find(t);
    return it == kTypes.end() ? std::nullopt : std::optional(it->second);
}

bool parse_bool(const std::string& s, bool& out) {
    if (s == "True" || s == "true" || s == "TRUE" || s == "1")
        out = true;
    else if (s == "False" || s == "false" || s == "FALSE" || s == "0")
        out = false;
    else
        return false;
    return true;
}

template <class T>
bool parse_numbers(const std::string& s, std::size_t n, std::vector<T>& out) {
    std::istringstream in(s);
    T x;
    out.clear();
    while (in >> x) out.push_back(x);
    return out.size() == n;
}

}  // namespace

Expected<LoadedVolume, Diagnostic> parse_metaimage(std::span<const std::uint8_t> bytes,
                                                   const std::string& name,
                                                   const std::filesystem::path& dir) {
    auto fail = [&](int line, std::string message) -> Expected<LoadedVolume, Diagnostic> {
        return unexpected(detail::located(name, line, std::move(message)));
    };
    detail::TextHeader header(bytes);
    LoadedVolume out;
    Volume& v = out.volume;
    v.source = name;
    std::optional<VoxelType> type;
    bool big_endian = false, compressed = false, have_dims = false;
    long header_size = 0;
    std::vector<double> offset, matrix;
    std::string data_file;
    int data_line = 0, type_line = 0;
    std::string_view line;
    while (header.next_line(line)) {
        const int at = header.line_number();
        if (line.empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string_view::npos)
            return fail(at, detail::str("expected \"Key = Value\" but found \"", line, "\""));
        const std::string key(detail::trim(line.substr(0, eq)));
        const std::string value(detail::trim(line.substr(eq + 1)));
        std::vector<double> nums;
        std::vector<int> ints;
        if (key == "NDims") {
            if (value != "3")
                return fail(at,
                            detail::str("NDims = ", value, " is not supported (only 3D volumes)"));
        } else if (key == "DimSize") {
            if (!parse_numbers(value, 3, ints) || std::min({ints[0], ints[1], ints[2]}) < 1)
                return fail(at, "DimSize must be three positive integers");
            v.dims = {ints[0], ints[1], ints[2]};
            have_dims = true;
        } else if (key == "ElementSpacing") {
            if (!parse_numbers(value, 3, nums))
                return fail(at, "ElementSpacing must be three numbers");
            for (std::size_t d = 0; d < 3; ++d) v.spacing[d] = nums[d] > 0 ? nums[d] : 1.0;
        } else if (key == "ElementType") {
            if (!(type = met_type(value)))
                return fail(at, detail::str("unsupported ElementType ", value));
            type_line = at;
        } else if (key == "ElementByteOrderMSB" || key == "BinaryDataByteOrderMSB" ||
                   key == "ByteOrderMSB") {
            if (!parse_bool(value, big_endian))
                return fail(at, detail::str(key, " must be True or False"));
        } else if (key == "CompressedData") {
            if (!parse_bool(value, compressed))
                return fail(at, "CompressedData must be True or False");
        } else if (key == "HeaderSize") {
            std::istringstream in(value);
            if (!(in >> header_size) || header_size < -1)
                return fail(at, "HeaderSize must be -1 or a byte count");
        } else if (key == "Offset" || key == "Position" || key == "Origin") {
            if (!parse_numbers(value, 3, offset))
                return fail(at, detail::str(key, " must be three numbers"));
        } else if (key == "TransformMatrix" || key == "Rotation" || key == "Orientation") {
            if (!parse_numbers(value, 9, matrix))
                return fail(at, detail::str(key, " must be nine numbers"));
        } else if (key == "ElementNumberOfChannels") {
            if (value != "1") return fail(at, "only one channel per voxel is supported");
        } else if (key == "ElementDataFile") {
            data_file = value;
            data_line = at;
            break;  // MetaIO: the last header line; LOCAL data start right after it
        }
        // Other keys (ObjectType, ElementSize, AnatomicalOrientation, ...) do not change
        // how the voxels are read.
    }
    if (!have_dims) return fail(header.line_number(), "the header has no DimSize");
    if (!type) return fail(header.line_number(), "the header has no ElementType");
    if (data_file.empty()) return fail(header.line_number(), "the header has no ElementDataFile");
    (void)type_line;
    v.stored_type = *type;
    v.index_to_world = glm::dmat4(1.0);
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
            // TransformMatrix is written row by row of the direction cosines; column c is
            // the direction of index axis c.
            const double dir_rc =
                matrix.empty() ? (r == c ? 1.0 : 0.0) : matrix[static_cast<std::size_t>(c * 3 + r)];
            v.index_to_world[c][r] = dir_rc * v.spacing[static_cast<std::size_t>(c)];
        }
        if (!offset.empty()) v.index_to_world[3][c] = offset[static_cast<std::size_t>(c)];
    }
    v.geometry = matrix.empty() ? Geometry::Spacing : Geometry::Sform;

    std::vector<std::uint8_t> detached, inflated;
    std::span<const std::uint8_t> payload;
    std::string data_name = name;
    if (data_file == "LOCAL") {
        payload = bytes.subspan(header.offset());
    } else {
        if (data_file == "LIST" || data_file.find('%') != std::string::npos)
            return fail(data_line, "multi-file data (LIST or a file pattern) is not supported");
        std::filesystem::path p;
        std::string why;
        if (!detail::read_detached(dir, data_file, p, detached, why))
            return fail(data_line, detail::str("ElementDataFile \"", p.string(), "\": ", why));
        payload = detached;
        data_name = p.string();
    }
    const std::size_t count = v.size(), need = count * voxel_bytes(*type);
    if (compressed) {
        std::string why;
        if (!detail::inflate_all(payload, inflated, why))
            return fail(data_line, detail::str("compressed data in ", data_name, ": ", why));
        payload = inflated;
    }
    const std::size_t skip = header_size == -1
                                 ? (payload.size() >= need ? payload.size() - need : 0)
                                 : static_cast<std::size_t>(header_size);
    if (payload.size() < skip + need)
        return fail(data_line, detail::str(data_name, " is too short: ", v.dims[0], "x", v.dims[1],
                                           "x", v.dims[2], " ", to_string(*type), " voxels need ",
                                           need, " bytes but there are ",
                                           payload.size() - std::min(payload.size(), skip)));
    v.voxels.resize(count);
    detail::decode_voxels(payload.data() + skip, count, *type, big_endian, v.voxels.data());
    return out;
}

}  // namespace fovea::models::volume
