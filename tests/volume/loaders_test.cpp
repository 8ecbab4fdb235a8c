// Volume loaders on the real files of tests/data/volume. Expected sums, ranges and
// voxels were computed independently with Python's struct/array modules.
#include "models/volume/volume_io.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>
#include <zlib.h>

#include "models/volume/phantom.h"
#include "tests/support/files.h"

namespace fs = std::filesystem;
using namespace fovea::models;
using namespace fovea::models::volume;

namespace {

fs::path data(const std::string& name) {
    return fovea::testing::test_data() / "volume" / name;
}

LoadedVolume load_ok(const fs::path& p) {
    auto v = load_volume(p);
    EXPECT_TRUE(v.has_value()) << (v ? "" : v.error().str());
    return v ? std::move(*v) : LoadedVolume{};
}

double sum(const Volume& v) {
    return std::accumulate(v.voxels.begin(), v.voxels.end(), 0.0);
}

void write(const fs::path& p, const std::string& header, const std::vector<std::uint8_t>& payload) {
    std::ofstream f(p, std::ios::binary);
    f << header;
    f.write(reinterpret_cast<const char*>(payload.data()),
            static_cast<std::streamsize>(payload.size()));
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<std::uint8_t> gzip(const std::vector<std::uint8_t>& raw) {
    z_stream zs{};
    deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);  // +16: gzip wrapper
    std::vector<std::uint8_t> out(deflateBound(&zs, static_cast<uLong>(raw.size())) + 64);
    zs.next_in = const_cast<Bytef*>(raw.data());
    zs.avail_in = static_cast<uInt>(raw.size());
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

}  // namespace

TEST(NiftiLoader, BigEndianInt16WithQformAndSform) {
    const LoadedVolume l = load_ok(data("monai__anatomical.nii"));
    const Volume& v = l.volume;
    EXPECT_EQ(v.dims, (std::array<int, 3>{33, 41, 25}));
    EXPECT_EQ(v.stored_type, VoxelType::Int16);
    EXPECT_EQ(v.spacing, (std::array<double, 3>{2, 2, 2}));
    EXPECT_EQ(v.range(), (std::pair<float, float>{-610, 30393}));
    EXPECT_DOUBLE_EQ(sum(v), 284166082.0);
    EXPECT_EQ(v.at(10, 20, 12), 10872.0f);
    // sform_code 2 wins; srow_x = (-2, 0, 0, 32): the x axis is flipped.
    EXPECT_EQ(v.geometry, Geometry::Sform);
    EXPECT_DOUBLE_EQ(v.index_to_world[0][0], -2.0);
    EXPECT_DOUBLE_EQ(v.index_to_world[3][0], 32.0);
    EXPECT_DOUBLE_EQ(v.index_to_world[3][1], -40.0);
}

TEST(NiftiLoader, QformOnlyLabelLandsOnTheSformGridOfItsImage) {
    const LoadedVolume image = load_ok(data("monai__anatomical.nii"));
    const LoadedVolume label = load_ok(data("monai__anatomical_label.nii.gz"));
    EXPECT_EQ(label.volume.stored_type, VoxelType::UInt16);
    EXPECT_EQ(label.volume.geometry, Geometry::Qform);
    EXPECT_DOUBLE_EQ(sum(label.volume), 330.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(label.volume.index_to_world[c][r], image.volume.index_to_world[c][r], 1e-5)
                << c << "," << r;
}

TEST(NiftiLoader, CaretExtensionGivesLabelNamesAndColours) {
    const LoadedVolume seg = load_ok(data("totalseg__example_seg.nii.gz"));
    EXPECT_EQ(seg.volume.dims, (std::array<int, 3>{122, 101, 30}));
    EXPECT_EQ(seg.volume.stored_type, VoxelType::UInt8);
    EXPECT_EQ(distinct_labels(seg.volume).size(), 42u);  // 41 organs and the background
    EXPECT_EQ(seg.labels.size(), 117u);
    ASSERT_NE(seg.labels.find(5), nullptr);
    EXPECT_EQ(seg.labels.find(5)->name, "liver");
    EXPECT_EQ(seg.labels.find(1)->name, "spleen");
    EXPECT_EQ(seg.labels.find(1)->rgba, (std::array<std::uint8_t, 4>{0, 255, 0, 255}));
    EXPECT_EQ(seg.labels.find("costal_cartilages")->value, 117);
    EXPECT_EQ(std::count(seg.volume.voxels.begin(), seg.volume.voxels.end(), 1.0f), 9452);
}

TEST(NiftiLoader, CtInHounsfieldUnitsOnTheSameGridAsItsSegmentation) {
    const LoadedVolume ct = load_ok(data("totalseg__example_ct_sm.nii.gz"));
    const LoadedVolume seg = load_ok(data("totalseg__example_seg.nii.gz"));
    EXPECT_EQ(ct.volume.range(), (std::pair<float, float>{-1100, 1207}));
    EXPECT_DOUBLE_EQ(sum(ct.volume), -130894872.0);
    EXPECT_TRUE(ct.volume.same_grid(seg.volume));
    EXPECT_NEAR(ct.volume.index_to_world[3][0], -177.956329, 1e-4);
    EXPECT_EQ(ct.volume.index_to_world, seg.volume.index_to_world);
}

TEST(NiftiLoader, AtlasWithJsonTableBeside) {
    const LoadedVolume atlas = load_ok(data("niivue__inia19-NeuroMaps.nii.gz"));
    EXPECT_EQ(atlas.volume.dims, (std::array<int, 3>{168, 206, 128}));
    EXPECT_EQ(atlas.volume.stored_type, VoxelType::Int16);
    EXPECT_EQ(atlas.volume.geometry, Geometry::Sform);  // sform code 1 only
    EXPECT_DOUBLE_EQ(atlas.volume.spacing[0], 0.5);
    const auto values = distinct_labels(atlas.volume);
    EXPECT_EQ(values.size(), 725u);
    EXPECT_EQ(values.back(), 1605);
    const auto beside = label_table_beside(data("niivue__inia19-NeuroMaps.nii.gz"));
    ASSERT_TRUE(beside.has_value());
    auto table = load_label_table(*beside);
    ASSERT_TRUE(table.has_value()) << table.error().str();
    EXPECT_EQ(table->size(), 1005u);
    for (int v : values) EXPECT_NE(table->find(v), nullptr) << "label " << v << " has no entry";
    // The T1 partner stores the same grid as qform and sform code 2.
    const LoadedVolume t1 = load_ok(data("niivue__inia19-t1-brain.nii.gz"));
    EXPECT_TRUE(t1.volume.same_grid(atlas.volume));
    EXPECT_EQ(t1.volume.index_to_world, atlas.volume.index_to_world);
    EXPECT_DOUBLE_EQ(sum(t1.volume), 75354547.0);
}

TEST(VtkLegacyLoader, IronProteinStructuredPoints) {
    const LoadedVolume l = load_ok(data("vtkdata__ironProt.vtk"));
    EXPECT_EQ(l.volume.dims, (std::array<int, 3>{68, 68, 68}));
    EXPECT_EQ(l.volume.stored_type, VoxelType::UInt8);
    EXPECT_EQ(l.volume.range(), (std::pair<float, float>{0, 255}));
    EXPECT_DOUBLE_EQ(sum(l.volume), 4131089.0);
}

TEST(MetaImageLoader, DetachedRawBesideTheHeader) {
    const LoadedVolume l = load_ok(data("vtkdata__HeadMRVolume/HeadMRVolume.mhd"));
    EXPECT_EQ(l.volume.dims, (std::array<int, 3>{48, 62, 42}));
    EXPECT_EQ(l.volume.spacing, (std::array<double, 3>{4, 4, 4}));
    EXPECT_DOUBLE_EQ(sum(l.volume), 3058332.0);
    EXPECT_EQ(l.volume.at(10, 20, 12), 59.0f);
}

// NRRD: the shared set has no NRRD file, so the tests write the real MR head in the
// encodings and byte orders the loader must read and compare with the MetaImage load.
TEST(NrrdLoader, RawGzipAsciiDetachedAndBigEndianAgreeWithMetaImage) {
    const LoadedVolume ref = load_ok(data("vtkdata__HeadMRVolume/HeadMRVolume.mhd"));
    const std::vector<std::uint8_t> raw =
        read_bytes(data("vtkdata__HeadMRVolume/HeadMRVolume.raw"));
    const fovea::testing::TempDir dir("volume_test");
    const std::string common =
        "type: unsigned char\ndimension: 3\nsizes: 48 62 42\nspacings: 4 4 4\n";
    write(dir / "raw.nrrd", "NRRD0004\n# a comment\n" + common + "encoding: raw\n\n", raw);
    write(dir / "gz.nrrd", "NRRD0004\n" + common + "encoding: gzip\n\n", gzip(raw));
    write(dir / "head.raw", "", raw);
    write(dir / "detached.nhdr", "NRRD0004\n" + common + "encoding: raw\ndata file: head.raw\n",
          {});
    std::string text;
    for (std::uint8_t b : raw) text += std::to_string(b) + ' ';
    write(dir / "ascii.nrrd", "NRRD0004\n" + common + "encoding: ascii\n\n" + text, {});
    for (const char* name : {"raw.nrrd", "gz.nrrd", "detached.nhdr", "ascii.nrrd"}) {
        const LoadedVolume l = load_ok(dir / name);
        EXPECT_EQ(l.volume.dims, ref.volume.dims) << name;
        EXPECT_EQ(l.volume.voxels, ref.volume.voxels) << name;
        EXPECT_DOUBLE_EQ(l.volume.spacing[2], 4.0) << name;
    }
    // uint16 big-endian with space directions and origin.
    std::vector<std::uint8_t> be;
    for (std::uint8_t b : raw)
        be.insert(be.end(), {static_cast<std::uint8_t>(b >> 1), static_cast<std::uint8_t>(b * 3)});
    write(dir / "be.nrrd",
          "NRRD0005\ntype: uint16\ndimension: 3\nspace: left-posterior-superior\nsizes: 48 62 42\n"
          "space directions: (0,4,0) (-4,0,0) (0,0,4)\nspace origin: (10,-20,30.5)\nendian: "
          "big\nencoding: gz\n\n",
          gzip(be));
    const LoadedVolume l = load_ok(dir / "be.nrrd");
    EXPECT_EQ(l.volume.stored_type, VoxelType::UInt16);
    EXPECT_EQ(l.volume.at(10, 20, 12),
              static_cast<float>((59 >> 1) * 256 + static_cast<std::uint8_t>(59 * 3)));
    EXPECT_EQ(l.volume.geometry, Geometry::Sform);
    EXPECT_DOUBLE_EQ(l.volume.index_to_world[0][1], 4.0);
    EXPECT_DOUBLE_EQ(l.volume.index_to_world[1][0], -4.0);
    EXPECT_DOUBLE_EQ(l.volume.index_to_world[3][2], 30.5);
}

TEST(VolumeLoaderErrors, NamesTheLineFieldOrByte) {
    const fovea::testing::TempDir dir("volume_test");
    write(dir / "bad_type.nrrd", "NRRD0004\ntype: complex\ndimension: 3\n\n", {});
    auto e = load_volume(dir / "bad_type.nrrd");
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.error().line, 2);
    EXPECT_NE(e.error().str().find("unsupported voxel type \"complex\""), std::string::npos)
        << e.error().str();

    write(dir / "short.nrrd",
          "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n", {1, 2, 3});
    e = load_volume(dir / "short.nrrd");
    ASSERT_FALSE(e.has_value());
    EXPECT_NE(e.error().str().find("need 64 bytes"), std::string::npos) << e.error().str();

    write(dir / "corrupt.nrrd",
          "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n",
          {0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3, 1, 2, 3});
    e = load_volume(dir / "corrupt.nrrd");
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.error().line, 5);  // the encoding line
    EXPECT_NE(e.error().str().find("gzip data"), std::string::npos) << e.error().str();

    // NIfTI: a real header with its datatype patched to 128 (RGB), then truncated.
    std::vector<std::uint8_t> nii = read_bytes(data("monai__anatomical.nii"));
    std::vector<std::uint8_t> patched = nii;
    patched[70] = 0, patched[71] = 128;  // big-endian short
    write(dir / "rgb.nii", "", patched);
    e = load_volume(dir / "rgb.nii");
    ASSERT_FALSE(e.has_value());
    EXPECT_NE(e.error().str().find("byte 70 (datatype): unsupported NIfTI datatype 128"),
              std::string::npos)
        << e.error().str();
    // A vox_offset no size_t holds (found by nifti_fuzz: the conversion was undefined).
    patched = nii;
    const float huge = 1.78599e31f;
    std::uint32_t bits;
    std::memcpy(&bits, &huge, sizeof bits);
    for (int b = 0; b < 4; ++b) patched[108 + b] = static_cast<std::uint8_t>(bits >> (24 - 8 * b));
    write(dir / "far.nii", "", patched);
    e = load_volume(dir / "far.nii");
    ASSERT_FALSE(e.has_value());
    EXPECT_NE(
        e.error().str().find("byte 108 (vox_offset): 1.78599e+31 is beyond the end of the file"),
        std::string::npos)
        << e.error().str();

    nii.resize(5000);
    write(dir / "cut.nii", "", nii);
    e = load_volume(dir / "cut.nii");
    ASSERT_FALSE(e.has_value());
    EXPECT_NE(e.error().str().find("file too short"), std::string::npos) << e.error().str();
    EXPECT_EQ(e.error().str().rfind((dir / "cut.nii").string(), 0), 0u)
        << "message starts with the file";

    write(dir / "bad.mhd",
          "NDims = 3\nDimSize = 4 4\nElementType = MET_UCHAR\nElementDataFile = x.raw\n", {});
    e = load_volume(dir / "bad.mhd");
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.error().line, 2);

    write(dir / "missing.mhd",
          "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = x.raw\n", {});
    e = load_volume(dir / "missing.mhd");
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.error().line, 4);
    EXPECT_NE(e.error().str().find("no such file"), std::string::npos) << e.error().str();

    std::vector<std::uint8_t> vtk = read_bytes(data("vtkdata__ironProt.vtk"));
    vtk.resize(1000);
    write(dir / "cut.vtk", "", vtk);
    e = load_volume(dir / "cut.vtk");
    ASSERT_FALSE(e.has_value());
    EXPECT_NE(e.error().str().find("binary data from byte 209 need 314432 bytes"),
              std::string::npos)
        << e.error().str();
}

// A volume from elsewhere names only files in its own folder (issue #24 item 4): an
// absolute data file, one reached through "..", or through a symbolic link that leads
// out, is refused before anything is read.
TEST(VolumeLoaderErrors, DetachedDataStaysInTheHeadersFolder) {
    const fovea::testing::TempDir dir("volume_test");
    std::filesystem::create_directories(dir / "scan");
    write(dir / "outside.raw", "", std::vector<std::uint8_t>(64, 7));
    std::filesystem::create_symlink(dir / "outside.raw", dir / "scan" / "link.raw");
    const std::string common = "type: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";
    for (const std::string& data :
         std::vector<std::string>{"../outside.raw", (dir / "outside.raw").string(), "link.raw"}) {
        write(dir / "scan" / "a.nhdr", "NRRD0004\n" + common + "data file: " + data + "\n", {});
        auto e = load_volume(dir / "scan" / "a.nhdr");
        ASSERT_FALSE(e.has_value()) << data;
        EXPECT_EQ(e.error().line, 6) << data;
        EXPECT_NE(e.error().str().find("a header names only files in its own folder"),
                  std::string::npos)
            << e.error().str();
        write(
            dir / "scan" / "a.mhd",
            "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = " + data + "\n",
            {});
        e = load_volume(dir / "scan" / "a.mhd");
        ASSERT_FALSE(e.has_value()) << data;
        EXPECT_EQ(e.error().line, 4) << data;
        EXPECT_NE(e.error().str().find("a header names only files in its own folder"),
                  std::string::npos)
            << e.error().str();
    }
    // Beside the header, or below it, is fine.
    std::filesystem::create_directories(dir / "scan" / "data");
    write(dir / "scan" / "data" / "in.raw", "", std::vector<std::uint8_t>(64, 7));
    write(dir / "scan" / "b.nhdr", "NRRD0004\n" + common + "data file: data/in.raw\n", {});
    const auto ok = load_volume(dir / "scan" / "b.nhdr");
    ASSERT_TRUE(ok.has_value()) << ok.error().str();
    EXPECT_EQ(ok->volume.at(1, 2, 3), 7.0f);
}

// make fuzz found it: a header whose data file is its own folder ("." or a name cut short
// by a NUL) aborted on a 2^64-byte allocation, since a folder opens as a stream of size -1.
TEST(VolumeLoaderErrors, ADataFileThatIsAFolderIsRefused) {
    const fovea::testing::TempDir dir("volume_test");
    std::filesystem::create_directories(dir / "scan" / "sub");
    const std::string common = "type: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";
    for (const std::string data : {".", "sub"}) {
        write(dir / "scan" / "a.nhdr", "NRRD0004\n" + common + "data file: " + data + "\n", {});
        auto e = load_volume(dir / "scan" / "a.nhdr");
        ASSERT_FALSE(e.has_value()) << data;
        EXPECT_NE(e.error().str().find("not a regular file"), std::string::npos) << e.error().str();
        write(
            dir / "scan" / "a.mhd",
            "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = " + data + "\n",
            {});
        e = load_volume(dir / "scan" / "a.mhd");
        ASSERT_FALSE(e.has_value()) << data;
        EXPECT_NE(e.error().str().find("not a regular file"), std::string::npos) << e.error().str();
    }
}

TEST(LabelJson, ErrorsGiveLineAndColumn) {
    auto t = parse_label_json("{\n  \"I\": [0, 1],\n  \"labels\": [\"a\" \"b\"]\n}", "t.json");
    ASSERT_FALSE(t.has_value());
    EXPECT_EQ(t.error().line, 3);
    EXPECT_EQ(t.error().column, 18);
}

TEST(ThresholdSegmentation, LabelsByInterval) {
    const Phantom cube = make_cube_phantom(8, 2, 5, 100.0f);
    const Volume labels = threshold_segmentation(cube.intensity, {50.0f, 150.0f});
    EXPECT_EQ(labels.at(0, 0, 0), 0.0f);
    EXPECT_EQ(labels.at(3, 3, 3), 1.0f);
    EXPECT_EQ(distinct_labels(labels), (std::vector<int>{0, 1}));
}

TEST(EnginePhantom, HasItsFourLabelledParts) {
    const Phantom ph = make_engine_phantom(64);
    EXPECT_EQ(distinct_labels(ph.labels), (std::vector<int>{0, 1, 2, 3, 4}));
    EXPECT_EQ(ph.table.find("cylinder_head")->value, kCylinderHead);
    EXPECT_EQ(ph.table.find("coolant_channels")->value, kCoolantChannels);
    // The centre of a bore is air, the block wall beside it aluminium (200).
    EXPECT_EQ(ph.labels.at(17, 32, 32), static_cast<float>(kAir));
    EXPECT_EQ(ph.labels.at(22, 38, 19), static_cast<float>(kBlock));
    EXPECT_EQ(ph.intensity.at(22, 38, 19), 200.0f);
    EXPECT_EQ(ph.intensity.range().first, 0.0f);
    EXPECT_GT(ph.intensity.range().second,
              200.0f);  // the manifold (240) is anti-aliased at 64^3
    EXPECT_LE(ph.intensity.range().second, 240.0f);
    // Deterministic: the same size gives the same voxels, whatever the thread count.
    EXPECT_EQ(make_engine_phantom(64, 1).intensity.voxels, ph.intensity.voxels);
}
