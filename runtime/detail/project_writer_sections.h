#pragma once
// The project writer (runtime/project_writer.h), one function per section like the
// loader's (project_sections.h), each beside the others of its part of the file.

#include "runtime/detail/toml_writer.h"
#include "runtime/project.h"

namespace fovea::runtime::detail {

void write_devices(TomlWriter& w, const Project& p);  // [[device]], project_writer_devices.cpp
void write_alarms(TomlWriter& w, const Project& p);   // [alarms], [[alarm]], likewise
void write_scene(TomlWriter& w, const Project& p);    // [[anchor]], [camera], [layout]
void write_groups(TomlWriter& w, const Project& p);   // [[group]], project_writer_board.cpp
void write_volume(TomlWriter& w, const Project& p);   // [volume], likewise
void write_sdof(TomlWriter& w, const Project& p);     // [sdof], likewise
void write_brushes(TomlWriter& w, const Project& p);  // [[brush]], likewise
void write_views(TomlWriter& w, const Project& p);    // [[view]], likewise

}  // namespace fovea::runtime::detail
