#pragma once
// Volume file loaders: NIfTI-1 (.nii, .nii.gz), NRRD (.nrrd, .nhdr; raw and gzip),
// MetaImage (.mhd + data file, .mha) and legacy VTK structured points (.vtk), plus
// label tables (a JSON table beside the volume, or the NIfTI Caret XML extension).
// Errors are located: text headers give the line, binary headers the byte offset and
// the field ("ct.nii: error: byte 70 (datatype): unsupported NIfTI datatype 128").
// Thread contract: pure functions, any thread.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "models/diagnostic.h"
#include "models/expected.h"
#include "models/volume/volume.h"

namespace fovea::models::volume {

struct LoadedVolume {
    Volume volume;
    LabelTable labels;  // names and colours the file itself carries (may be empty)
};

// Picks the reader by the file name (.nii, .nii.gz, .nrrd, .nhdr, .mhd, .mha, .vtk).
Expected<LoadedVolume, Diagnostic> load_volume(const std::filesystem::path& file);

// The readers on bytes already in memory; `name` is used in messages and `dir` to find
// detached data files (NRRD "data file", MetaImage ElementDataFile).
Expected<LoadedVolume, Diagnostic> parse_nifti(std::span<const std::uint8_t> bytes,
                                               const std::string& name);
Expected<LoadedVolume, Diagnostic> parse_nrrd(std::span<const std::uint8_t> bytes,
                                              const std::string& name,
                                              const std::filesystem::path& dir);
Expected<LoadedVolume, Diagnostic> parse_metaimage(std::span<const std::uint8_t> bytes,
                                                   const std::string& name,
                                                   const std::filesystem::path& dir);
Expected<LoadedVolume, Diagnostic> parse_vtk_legacy(std::span<const std::uint8_t> bytes,
                                                    const std::string& name);

// A label table file: the niivue JSON form (parallel arrays "I", "labels", "R", "G",
// "B", "A") or a Caret XML <LabelTable>.
Expected<LabelTable, Diagnostic> load_label_table(const std::filesystem::path& file);
Expected<LabelTable, Diagnostic> parse_label_json(std::string_view text, const std::string& name);
// The <Label Key=".." Red=".." ...>name</Label> entries of Caret XML (colours 0..1).
Expected<LabelTable, Diagnostic> parse_caret_labels(std::string_view xml, const std::string& name);

// "atlas.nii.gz" -> "atlas.json" when that file exists.
std::optional<std::filesystem::path> label_table_beside(const std::filesystem::path& volume);

}  // namespace fovea::models::volume
