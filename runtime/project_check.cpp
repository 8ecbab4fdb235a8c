#include "runtime/project_check.h"

#include "runtime/project_writer.h"

namespace fovea::runtime {

models::Expected<Project, models::Diagnostics> reread_project(const Project& project) {
    const std::string text = write_project(project, project.file.parent_path());
    auto loaded = load_project_text(text, project.file);
    if (!loaded) return loaded;
    // Where things were written is the edited file's, not the written text's.
    loaded->file = project.file;
    return loaded;
}

}  // namespace fovea::runtime
