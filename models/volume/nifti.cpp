// NIfTI-1 reader (nifti1.h of the NIfTI Data Format Working Group, 2004): the 348-byte
// header in either byte order, qform (method 2) and sform (method 3) geometry, header
// extensions (a Caret XML label table is read), scl_slope/scl_inter scaling.

#include <cmath>
#include <cstring>

#include "models/volume/detail/raw_io.h"
#include "models/volume/volume_io.h"

namespace fovea::models::volume {

namespace {

constexpr std::size_t kHeaderSize = 348;

class HeaderView {
  public:
    HeaderView(std::span<const std::uint8_t> b, bool swap) : b_(b), swap_(swap) {}
    template <class T>
    T get(std::size_t offset) const {
        std::uint8_t raw[sizeof(T)];
        std::memcpy(raw, b_.data() + offset, sizeof(T));
        if (swap_)
            for (std::size_t k = 0; k < sizeof(T) / 2; ++k)
                std::swap(raw[k], raw[sizeof(T) - 1 - k]);
        T v;
        std::memcpy(&v, raw, sizeof(T));
        return v;
    }
    std::int16_t i16(std::size_t o) const { return get<std::int16_t>(o); }
    std::int32_t i32(std::size_t o) const { return get<std::int32_t>(o); }
    float f32(std::size_t o) const { return get<float>(o); }

  private:
    std::span<const std::uint8_t> b_;
    bool swap_;
};

std::optional<VoxelType> nifti_type(int datatype) {
    switch (datatype) {  // nifti1.h DT_* codes
        case 2:
            return VoxelType::UInt8;
        case 4:
            return VoxelType::Int16;
        case 8:
            return VoxelType::Int32;
        case 16:
            return VoxelType::Float32;
        case 64:
            return VoxelType::Float64;
        case 256:
            return VoxelType::Int8;
        case 512:
            return VoxelType::UInt16;
        case 768:
            return VoxelType::UInt32;
        default:
            return std::nullopt;
    }
}

// Method 2 of nifti1.h: rotation from the quaternion (b, c, d), qfac from pixdim[0].
glm::dmat4 qform_matrix(const HeaderView& h) {
    const double b = h.f32(256), c = h.f32(260), d = h.f32(264);
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    const double qfac = h.f32(76) < 0 ? -1.0 : 1.0;
    const double dx = h.f32(80), dy = h.f32(84), dz = h.f32(88) * qfac;
    const double r[3][3] = {
        {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
        {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
        {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
    glm::dmat4 m(1.0);
    for (int row = 0; row < 3; ++row) {
        m[0][row] = r[row][0] * dx;
        m[1][row] = r[row][1] * dy;
        m[2][row] = r[row][2] * dz;
    }
    m[3][0] = h.f32(268);
    m[3][1] = h.f32(272);
    m[3][2] = h.f32(276);
    return m;
}

glm::dmat4 sform_matrix(const HeaderView& h) {
    glm::dmat4 m(1.0);
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col)
            m[col][row] = h.f32(280 + static_cast<std::size_t>(row * 16 + col * 4));
    return m;
}

// Extensions follow the header when byte 348 is non-zero (nifti1.h, "extension"):
// esize (a multiple of 16, including its 8-byte head), ecode, then data.
std::optional<Diagnostic> read_extensions(std::span<const std::uint8_t> bytes, const HeaderView& h,
                                          std::size_t vox_offset, const std::string& name,
                                          LabelTable& labels) {
    if (bytes.size() < kHeaderSize + 4 || bytes[kHeaderSize] == 0) return std::nullopt;
    std::size_t at = kHeaderSize + 4;
    while (at + 8 <= vox_offset) {
        const std::int32_t esize = h.i32(at), ecode = h.i32(at + 4);
        if (esize < 8 || esize % 16 != 0 || at + static_cast<std::size_t>(esize) > vox_offset)
            return detail::located(
                name, 0,
                detail::str("byte ", at, " (extension esize): extension size ", esize,
                            " is not a multiple of 16 that fits before vox_offset ", vox_offset));
        const std::string_view data(reinterpret_cast<const char*>(bytes.data() + at + 8),
                                    static_cast<std::size_t>(esize) - 8);
        // ecode 0 is "unknown private format"; Caret (ecode 30) and tools such as
        // TotalSegmentator store a Caret XML label table there.
        if ((ecode == 0 || ecode == 30) && data.find("<LabelTable") != std::string_view::npos) {
            auto table = parse_caret_labels(data, name);
            if (!table) return table.error();
            labels = std::move(*table);
        }
        at += static_cast<std::size_t>(esize);
    }
    return std::nullopt;
}

}  // namespace

Expected<LoadedVolume, Diagnostic> parse_nifti(std::span<const std::uint8_t> bytes,
                                               const std::string& name) {
    auto fail = [&](std::string message) -> Expected<LoadedVolume, Diagnostic> {
        return unexpected(detail::located(name, 0, std::move(message)));
    };
    if (bytes.size() < kHeaderSize)
        return fail(detail::str("file too short for a NIfTI-1 header: expected at least ",
                                kHeaderSize, " bytes but got ", bytes.size()));
    // sizeof_hdr must read 348; read the other way round it tells the byte order.
    bool swap = false;
    {
        const HeaderView native(bytes, false), swapped(bytes, true);
        if (native.i32(0) == 348)
            swap = false;
        else if (swapped.i32(0) == 348)
            swap = true;
        else
            return fail(detail::str(
                "byte 0 (sizeof_hdr): expected 348 in either byte order but got ", native.i32(0)));
    }
    const HeaderView h(bytes, swap);
    if (std::memcmp(bytes.data() + 344, "n+1", 4) != 0 &&
        std::memcmp(bytes.data() + 344, "ni1", 4) != 0)
        return fail(
            "byte 344 (magic): expected \"n+1\" (single file) or \"ni1\" (header/image pair)");
    if (std::memcmp(bytes.data() + 344, "ni1", 4) == 0)
        return fail(
            "byte 344 (magic): \"ni1\" is a separate .hdr/.img pair; only single-file .nii is "
            "supported");
    const int ndim = h.i16(40);
    if (ndim < 1 || ndim > 7)
        return fail(detail::str("byte 40 (dim[0]): ", ndim, " dimensions, expected 1 to 7"));
    LoadedVolume out;
    Volume& v = out.volume;
    v.source = name;
    for (int d = 0; d < 3; ++d) {
        const int n = d < ndim ? h.i16(42 + static_cast<std::size_t>(2 * d)) : 1;
        if (n < 1)
            return fail(detail::str("byte ", 42 + 2 * d, " (dim[", d + 1, "]): size ", n,
                                    " must be at least 1"));
        v.dims[static_cast<std::size_t>(d)] = n;
    }
    for (int d = 3; d < ndim; ++d)
        if (h.i16(42 + static_cast<std::size_t>(2 * d)) > 1)
            return fail(detail::str("byte ", 42 + 2 * d, " (dim[", d + 1,
                                    "]): ", h.i16(42 + static_cast<std::size_t>(2 * d)),
                                    " volumes in a time series; only one 3D volume is supported"));
    const int datatype = h.i16(70);
    const auto type = nifti_type(datatype);
    if (!type)
        return fail(detail::str("byte 70 (datatype): unsupported NIfTI datatype ", datatype));
    v.stored_type = *type;
    if (h.i16(72) != static_cast<int>(voxel_bytes(*type) * 8))
        return fail(detail::str("byte 72 (bitpix): ", h.i16(72), " bits does not match datatype ",
                                datatype, " (", voxel_bytes(*type) * 8, " bits)"));
    for (int d = 0; d < 3; ++d) {
        const double s = std::abs(h.f32(80 + static_cast<std::size_t>(4 * d)));
        v.spacing[static_cast<std::size_t>(d)] = s > 0 && std::isfinite(s) ? s : 1.0;
    }
    const float vox_offset_f = h.f32(108);
    if (!(vox_offset_f >= static_cast<float>(kHeaderSize)))
        return fail(detail::str("byte 108 (vox_offset): ", vox_offset_f,
                                " is before the end of the 348-byte header"));
    // Checked as a float first: a corrupt offset beyond any file (even inf) must not reach
    // the conversion, which is undefined for values a size_t cannot hold.
    if (!(vox_offset_f <= static_cast<float>(bytes.size())))
        return fail(detail::str("byte 108 (vox_offset): ", vox_offset_f,
                                " is beyond the end of the file (", bytes.size(), " bytes)"));
    const auto vox_offset = static_cast<std::size_t>(vox_offset_f);
    const std::size_t need = vox_offset + v.size() * voxel_bytes(*type);
    if (bytes.size() < need)
        return fail(detail::str("file too short: ", v.dims[0], "x", v.dims[1], "x", v.dims[2], " ",
                                to_string(*type), " voxels from byte ", vox_offset, " need ", need,
                                " bytes but the file has ", bytes.size()));
    if (auto e = read_extensions(bytes, h, vox_offset, name, out.labels))
        return unexpected(std::move(*e));

    // nifti1.h: sform (method 3) when sform_code > 0, else qform (method 2) when
    // qform_code > 0, else the pixdim scaling of method 1.
    const int qform_code = h.i16(252), sform_code = h.i16(254);
    if (sform_code > 0) {
        v.index_to_world = sform_matrix(h);
        v.geometry = Geometry::Sform;
    } else if (qform_code > 0) {
        v.index_to_world = qform_matrix(h);
        v.geometry = Geometry::Qform;
    } else {
        v.index_to_world = glm::dmat4(1.0);
        for (int d = 0; d < 3; ++d) v.index_to_world[d][d] = v.spacing[static_cast<std::size_t>(d)];
        v.geometry = Geometry::Spacing;
    }
    v.voxels.resize(v.size());
    detail::decode_voxels(bytes.data() + vox_offset, v.size(), *type,
                          swap != detail::host_is_big_endian(), v.voxels.data());
    // scl_slope 0 means "no scaling" (nifti1.h).
    const float slope = h.f32(112), inter = h.f32(116);
    if (slope != 0.0f && std::isfinite(slope) && std::isfinite(inter) &&
        (slope != 1.0f || inter != 0.0f))
        for (float& x : v.voxels) x = x * slope + inter;
    return out;
}

}  // namespace fovea::models::volume
