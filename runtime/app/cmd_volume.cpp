// fovea volume VOLUME ... --out img.png: two-level volume rendering without a window.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "instruments/volume/png.h"
#include "instruments/volume/renderer.h"
#include "instruments/volume/volume_source.h"
#include "runtime/app/cli.h"
#include "runtime/app/cli_values.h"
#include "runtime/app/commands.h"
#include "runtime/app/volume_project.h"
#include "runtime/session.h"

namespace fovea::runtime::app {

namespace volume = instruments::volume;

namespace {

struct VolumeOptions {
    std::string volume;  // or --project
    std::string project;
    std::string out;
    std::string labels, label_table;
    std::vector<float> thresholds;
    std::vector<std::string> styles, dois;
    std::string global, gradients;
    std::string clip, clip_objects, clip_style;
    PixelSize size{512, 512};
    int threads = 2;
    volume::Scene scene;  // the camera and the step, from the options
};

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> out;
    for (std::size_t start = 0;;) {
        const auto at = s.find(sep, start);
        out.push_back(
            s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
        if (at == std::string_view::npos) return out;
        start = at + 1;
    }
}

template <class T>
bool parse_number(std::string_view s, T& out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

models::Diagnostic error(std::string message) {
    return {.message = std::move(message)};
}

// The objects one --style OBJECT=MODE[:OPACITY] gives which style.
struct StyleChange {
    std::vector<int> objects;
    std::optional<volume::LocalMode> mode;  // none: hide
    float opacity = -1.0f;                  // negative: the mode's default
};

models::Expected<StyleChange, models::Diagnostic> parse_style(const volume::RenderVolume& vol,
                                                              std::string_view spec) {
    const auto eq = spec.rfind('=');
    if (eq == std::string_view::npos)
        return models::unexpected(error(fmt::format("--style {}: expected OBJECT=MODE", spec)));
    const std::string_view object = spec.substr(0, eq);
    const auto parts = split(spec.substr(eq + 1), ':');
    StyleChange change;
    if (parts.size() > 2 || (parts.size() == 2 && (!parse_number(parts[1], change.opacity) ||
                                                   change.opacity < 0 || change.opacity > 1)))
        return models::unexpected(
            error(fmt::format("--style {}: OPACITY after ':' must be a number from 0 to 1", spec)));
    change.mode = volume::parse_local_mode(parts[0]);
    if (!change.mode && parts[0] != "hide")
        return models::unexpected(error(fmt::format(
            "--style {}: unknown mode '{}' (dvr, mip, lmip, surface, xray, contour, hide)", spec,
            parts[0])));
    if (object == "*") {
        for (std::size_t o = 0; o < vol.objects().size(); ++o)
            if (vol.objects()[o].label != 0) change.objects.push_back(static_cast<int>(o));
        return change;
    }
    const int o = vol.find_object(object);
    if (o < 0) {
        std::string known;
        for (const auto& obj : vol.objects())
            if (known.size() < 300)
                known += fmt::format("{}{} ({})", known.empty() ? "" : ", ", obj.label, obj.name);
        return models::unexpected(
            error(fmt::format("--style {}: no object '{}' in the volume (objects: {}{})", spec,
                              object, known, known.size() >= 300 ? ", ..." : "")));
    }
    change.objects.push_back(o);
    return change;
}

void apply(const volume::RenderVolume& vol, const StyleChange& change, volume::Scene& scene) {
    for (int o : change.objects) {
        volume::ObjectStyle s =
            volume::default_style(vol, o, change.mode.value_or(volume::LocalMode::Dvr));
        s.visible = change.mode.has_value();
        if (change.opacity >= 0) s.opacity = change.opacity;
        scene.looks[static_cast<std::size_t>(o)].a = s;
    }
}

// --clip AXIS>FRACTION with --clip-objects and --clip-style.
models::Expected<volume::ClipPlane, models::Diagnostic> parse_clip(const volume::RenderVolume& vol,
                                                                   const VolumeOptions& o) {
    const std::string_view c = o.clip;
    if (c.size() < 3 || (c[0] != 'x' && c[0] != 'y' && c[0] != 'z') || (c[1] != '>' && c[1] != '<'))
        return models::unexpected(error(
            fmt::format("--clip {}: expected AXIS>FRACTION or AXIS<FRACTION, as in x>0.5", c)));
    float fraction = 0;
    if (!parse_number(c.substr(2), fraction))
        return models::unexpected(error(fmt::format("--clip {}: FRACTION must be a number", c)));
    volume::ClipPlane plane;
    plane.normal = glm::vec3(0.0f);
    plane.normal[c[0] - 'x'] = c[1] == '>' ? 1.0f : -1.0f;
    plane.offset = c[1] == '>' ? fraction : -fraction;
    if (!o.clip_objects.empty())
        for (std::string_view name : split(o.clip_objects, ',')) {
            const int object = vol.find_object(name);
            if (object < 0)
                return models::unexpected(
                    error(fmt::format("--clip-objects: no object '{}' in the volume", name)));
            plane.objects.push_back(object);
        }
    if (!o.clip_style.empty()) {
        const auto mode = volume::parse_local_mode(o.clip_style);
        if (!mode)
            return models::unexpected(
                error(fmt::format("--clip-style {}: unknown mode", o.clip_style)));
        // The cut part in the other mode, in a neutral grey so it reads as context.
        volume::ObjectStyle s = volume::default_style(
            vol,
            plane.objects.empty() ? 1 % static_cast<int>(vol.objects().size()) : plane.objects[0],
            *mode);
        s.colour = glm::vec3(0.7f);
        s.opacity = 0.6f;
        plane.clipped_style = s;
    }
    return plane;
}

int write_image(const volume::RenderVolume& rv, const volume::Scene& scene, const VolumeOptions& o,
                const std::string& what) {
    volume::Image image;
    const volume::RenderStats stats =
        volume::render(rv, scene, o.size.width, o.size.height, image, {.threads = o.threads});
    if (const auto written = volume::write_png(o.out, image.width, image.height, image.rgba);
        !written) {
        fmt::print(stderr, "fovea volume: {}\n", written.error().str());
        return kInputError;
    }
    fmt::print("{}: {}x{}x{} voxels, {} objects -> {} ({}x{}, {} samples, {} positions skipped)\n",
               what, rv.dims().x, rv.dims().y, rv.dims().z, rv.objects().size(), o.out,
               o.size.width, o.size.height, stats.samples, stats.positions_skipped);
    return kOk;
}

// One --doi NAME=DOI.
struct DoiSetting {
    std::string name;  // an object, or a signal linked to objects
    float doi = 0;
};

models::Expected<DoiSetting, models::Diagnostic> parse_doi(const std::string& spec) {
    const auto eq = spec.rfind('=');
    DoiSetting setting;
    if (eq == std::string::npos ||
        !parse_number(std::string_view(spec).substr(eq + 1), setting.doi) || setting.doi < 0 ||
        setting.doi > 1)
        return models::unexpected(
            error(fmt::format("--doi {}: expected NAME=DOI with DOI from 0 to 1", spec)));
    setting.name = spec.substr(0, eq);
    return setting;
}

// Raises each object that is the setting's name or is linked to that signal; false when
// none is.
bool raise_interest(const volume::RenderVolume& rv, volume::FocusContext& fc,
                    const DoiSetting& setting) {
    bool matched = false;
    for (std::size_t o = 0; o < fc.size(); ++o) {
        const auto& sig = fc.signals(static_cast<int>(o));
        if (rv.find_object(setting.name) == static_cast<int>(o) ||
            std::find(sig.begin(), sig.end(), setting.name) != sig.end()) {
            fc.set_doi(static_cast<int>(o),
                       std::max(setting.doi, fc.doi(static_cast<int>(o))));  // fuzzy OR
            matched = true;
        }
    }
    return matched;
}

// --project: the [volume] of a project with its focus/context styles at given DOIs.
int render_project(const CLI::App& command, const VolumeOptions& o) {
    auto session = runtime::Session::open(o.project, {});
    if (!session) {
        fmt::print(stderr, "{}", session.error().str());
        return kInputError;
    }
    const auto& config = (*session)->project().volume;
    if (!config) {
        fmt::print(stderr, "{}: error: the project has no [volume] section\n", o.project);
        return kInputError;
    }
    auto setup = setup_volume(*config, o.threads);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error().str());
        return kInputError;
    }
    const volume::RenderVolume& rv = *setup->volume;
    volume::FocusContext& fc = *setup->focus_context;
    for (const std::string& spec : o.dois) {
        const auto setting = parse_doi(spec);
        if (!setting) return usage_error(command, setting.error().message);
        if (!raise_interest(rv, fc, *setting))
            return usage_error(
                command, fmt::format("--doi {}: '{}' is neither an object nor a linked signal",
                                     spec, setting->name));
    }
    // Settle the transitions: the picture after the DOI has been held for a while.
    fc.step(0);
    fc.step(10'000'000'000);
    volume::Scene scene = o.scene;
    scene.looks = fc.looks();
    scene.global = setup->global;
    return write_image(rv, scene, o, o.project);
}

int render_volume(const CLI::App& command, const VolumeOptions& o) {
    if (!o.project.empty()) return render_project(command, o);
    if (o.volume.empty()) return usage_error(command, "no volume given (VOLUME or --project)");
    for (std::size_t i = 1; i < o.thresholds.size(); ++i)
        if (o.thresholds[i] <= o.thresholds[i - 1])
            return usage_error(command, "--threshold: values must be ascending");
    volume::VolumeSource source;
    source.volume = o.volume;
    source.labels = o.labels;
    source.label_table = o.label_table;
    source.thresholds = o.thresholds;
    if (o.gradients == "central")
        source.build.gradients = volume::GradientEstimator::CentralDifferences;
    source.build.threads = o.threads;
    volume::Scene scene = o.scene;
    if (!o.global.empty()) scene.global = *volume::parse_global_mode(o.global);

    auto vol = volume::open_volume(source);
    if (!vol) {
        fmt::print(stderr, "{}\n", vol.error().str());
        return kInputError;
    }
    const volume::RenderVolume& rv = **vol;
    scene.looks = volume::default_scene(rv, volume::LocalMode::Dvr).looks;
    for (const std::string& spec : o.styles) {
        auto change = parse_style(rv, spec);
        if (!change) return usage_error(command, change.error().message);
        apply(rv, *change, scene);
    }
    if (!o.clip.empty()) {
        auto plane = parse_clip(rv, o);
        if (!plane) return usage_error(command, plane.error().message);
        scene.clip_planes.push_back(std::move(*plane));
    }
    return write_image(rv, scene, o, source.volume);
}

void declare_view_options(CLI::App& command, VolumeOptions& o) {
    command.add_option("--size", o.size, "the image")
        ->type_name("WxH")
        ->default_str("512x512")
        ->check(pixel_size(1, 16384, "as in 512x512"));
    command.add_option("--yaw", o.scene.camera.yaw_deg, "the view around the volume's z axis")
        ->type_name("DEG")
        ->capture_default_str()
        ->check(real_number(-1e30, 1e30, false, "must be a number"));
    command.add_option("--pitch", o.scene.camera.pitch_deg, "the view's elevation")
        ->type_name("DEG")
        ->capture_default_str()
        ->check(real_number(-1e30, 1e30, false, "must be a number"));
    command.add_option("--zoom", o.scene.camera.zoom, "1: the box diagonal fills the image")
        ->type_name("Z")
        ->capture_default_str()
        ->check(real_number(0, 1e30, true, "must be a number above 0"));
    command.add_option("--step", o.scene.step, "the sample distance, in voxels")
        ->type_name("VOXELS")
        ->capture_default_str()
        ->check(real_number(0, 1e30, true, "must be a number above 0"));
    command.add_option("--threads", o.threads, "render on at most this many threads")
        ->type_name("N")
        ->capture_default_str()
        ->transform(whole_number(1, 256, "must be a number from 1 to 256"));
    command.add_option("--out", o.out, "the PNG to write")->type_name("IMG.png")->required();
}

}  // namespace

Command declare_volume(CLI::App& fovea) {
    auto* command =
        fovea.add_subcommand("volume", "render a volume headless (two-level volume rendering)");
    auto o = std::make_shared<VolumeOptions>();
    command->add_option("VOLUME", o->volume,
                        ".nii, .nii.gz, .nrrd, .nhdr, .mhd, .mha, .vtk, or phantom[:SIZE] for the "
                        "engine phantom");
    command->add_option("--project", o->project, "draw the project's [volume] with its styles")
        ->type_name("PROJECT");
    repeatable(
        command->add_option("--doi", o->dois,
                            "with --project: the degree of interest (0..1) of an object or of a "
                            "signal (all objects linked to it), which picks focus or context"))
        ->type_name("NAME=DOI");
    command->add_option("--labels", o->labels, "a label map on the same grid")->type_name("MAP");
    command->add_option("--label-table", o->label_table, "label names (niivue JSON or Caret XML)")
        ->type_name("T");
    repeatable(command->add_option("--threshold", o->thresholds,
                                   "segment by these data values, ascending"))
        ->type_name("V,...")
        ->delimiter(',')
        ->check(real_number(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                            false, "'{}' is not a number"));
    repeatable(
        command->add_option("--style", o->styles,
                            "OBJECT (a label value or name, '*' for all) in MODE: dvr, mip, lmip, "
                            "surface, xray, contour or hide"))
        ->type_name("OBJECT=MODE[:OPACITY]");
    command->add_option("--global", o->global, "how the objects are composited")
        ->type_name("dvr|mip")
        ->check(one_of({"dvr", "mip"}, "must be dvr or mip"));
    command
        ->add_option("--clip", o->clip, "cut away the part beyond the plane (FRACTION of the box)")
        ->type_name("AXIS>FRACTION|AXIS<FRACTION");
    command->add_option("--clip-objects", o->clip_objects, "the objects --clip cuts (default all)")
        ->type_name("A,B");
    command->add_option("--clip-style", o->clip_style, "draw the cut part in this mode")
        ->type_name("MODE");
    command->add_option("--gradients", o->gradients, "how gradients are estimated")
        ->type_name("regression|central")
        ->default_str("regression")
        ->check(one_of({"regression", "central"}, "must be regression or central"));
    declare_view_options(*command, *o);
    command->footer(
        "Objects without --style are drawn in dvr; the background (label 0) is hidden unless "
        "styled.\n\n"
        "examples: fovea volume ct.nii.gz --labels seg.nii.gz --style '*=contour' --style "
        "liver=surface --out ct.png\n"
        "          fovea volume phantom --clip 'x>0.5' --clip-style contour --out engine.png\n"
        "          fovea volume --project PROJECT --doi coolant_temp=1 --out volume.png\n\n" +
        std::string(kExitCodes));
    return {command, [command, o] { return render_volume(*command, *o); }};
}

}  // namespace fovea::runtime::app
