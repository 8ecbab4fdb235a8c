// fovea volume VOLUME ... --out img.png: two-level volume rendering without a window.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "instruments/volume/png.h"
#include "instruments/volume/renderer.h"
#include "instruments/volume/volume_source.h"
#include "runtime/app/cli.h"
#include "runtime/app/volume_project.h"
#include "runtime/project.h"

namespace fovea::runtime::app {

namespace {

const CommandSpec kVolume{
    "volume",
    "fovea volume VOLUME [--labels MAP] [--label-table T] [--threshold V,...] [--style "
    "OBJECT=MODE[:OPACITY] ...]\n"
    "                    [--global dvr|mip] [--size WxH] [--yaw DEG] [--pitch DEG] [--zoom Z]\n"
    "                    [--clip AXIS>FRACTION|AXIS<FRACTION] [--clip-objects A,B] [--clip-style "
    "MODE]\n"
    "                    [--gradients regression|central] [--step VOXELS] [--threads N] --out "
    "IMG.png\n"
    "       fovea volume --project PROJECT [--doi NAME=DOI ...] [view and size options] --out "
    "IMG.png\n"
    "  Renders VOLUME (.nii, .nii.gz, .nrrd, .nhdr, .mhd, .mha, .vtk, or 'phantom[:SIZE]' for the "
    "engine\n"
    "  phantom) with two-level volume rendering into a PNG. OBJECT is a label value or name ('*' "
    "for all);\n"
    "  MODE is dvr, mip, lmip, surface, xray, contour or hide. Objects without --style are drawn "
    "in dvr;\n"
    "  the background (label 0) is hidden unless styled. --clip cuts away the part beyond the "
    "plane\n"
    "  (x, y or z; FRACTION of the box) from --clip-objects (default all), drawn in --clip-style "
    "if given.\n"
    "  With --project, the project's [volume] is drawn with its styles; --doi sets the degree of "
    "interest\n"
    "  (0..1) of an object or of a signal (all objects linked to it), which picks focus or "
    "context.",
    {"labels", "label-table", "threshold", "style", "global", "size", "yaw", "pitch", "zoom",
     "clip", "clip-objects", "clip-style", "gradients", "step", "threads", "out", "project", "doi"},
    {}};

template <class T>
bool parse_number(std::string_view s, T& out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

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

// Applies one --style OBJECT=MODE[:OPACITY]; returns an error message or "".
std::string apply_style(const instruments::volume::RenderVolume& vol,
                        instruments::volume::Scene& scene, std::string_view spec) {
    const auto eq = spec.rfind('=');
    if (eq == std::string_view::npos) return fmt::format("--style {}: expected OBJECT=MODE", spec);
    const std::string_view object = spec.substr(0, eq);
    const auto parts = split(spec.substr(eq + 1), ':');
    const std::string_view mode_name = parts[0];
    float opacity = -1.0f;
    if (parts.size() > 2 ||
        (parts.size() == 2 && (!parse_number(parts[1], opacity) || opacity < 0 || opacity > 1)))
        return fmt::format("--style {}: OPACITY after ':' must be a number from 0 to 1", spec);
    const auto mode = instruments::volume::parse_local_mode(mode_name);
    if (!mode && mode_name != "hide")
        return fmt::format(
            "--style {}: unknown mode '{}' (dvr, mip, lmip, surface, xray, contour, hide)", spec,
            mode_name);
    std::vector<int> targets;
    if (object == "*") {
        for (std::size_t o = 0; o < vol.objects().size(); ++o)
            if (vol.objects()[o].label != 0) targets.push_back(static_cast<int>(o));
    } else {
        const int o = vol.find_object(object);
        if (o < 0) {
            std::string known;
            for (const auto& obj : vol.objects())
                if (known.size() < 300)
                    known +=
                        fmt::format("{}{} ({})", known.empty() ? "" : ", ", obj.label, obj.name);
            return fmt::format("--style {}: no object '{}' in the volume (objects: {}{})", spec,
                               object, known, known.size() >= 300 ? ", ..." : "");
        }
        targets.push_back(o);
    }
    for (int o : targets) {
        instruments::volume::ObjectStyle s = instruments::volume::default_style(
            vol, o, mode.value_or(instruments::volume::LocalMode::Dvr));
        s.visible = mode.has_value();
        if (opacity >= 0) s.opacity = opacity;
        scene.looks[static_cast<std::size_t>(o)].a = s;
    }
    return {};
}

std::string apply_clip(const instruments::volume::RenderVolume& vol,
                       instruments::volume::Scene& scene, const CommandLine& cl) {
    const auto clip = cl.value("clip");
    if (!clip) return {};
    const std::string_view c = *clip;
    if (c.size() < 3 || (c[0] != 'x' && c[0] != 'y' && c[0] != 'z') || (c[1] != '>' && c[1] != '<'))
        return fmt::format("--clip {}: expected AXIS>FRACTION or AXIS<FRACTION, as in x>0.5", c);
    float fraction = 0;
    if (!parse_number(c.substr(2), fraction))
        return fmt::format("--clip {}: FRACTION must be a number", c);
    instruments::volume::ClipPlane plane;
    plane.normal = glm::vec3(0.0f);
    plane.normal[c[0] - 'x'] = c[1] == '>' ? 1.0f : -1.0f;
    plane.offset = c[1] == '>' ? fraction : -fraction;
    if (auto objects = cl.value("clip-objects"))
        for (std::string_view name : split(*objects, ',')) {
            const int o = vol.find_object(name);
            if (o < 0) return fmt::format("--clip-objects: no object '{}' in the volume", name);
            plane.objects.push_back(o);
        }
    if (auto style = cl.value("clip-style")) {
        const auto mode = instruments::volume::parse_local_mode(*style);
        if (!mode) return fmt::format("--clip-style {}: unknown mode", *style);
        // The cut part in the other mode, in a neutral grey so it reads as context.
        instruments::volume::ObjectStyle s = instruments::volume::default_style(
            vol,
            plane.objects.empty() ? 1 % static_cast<int>(vol.objects().size()) : plane.objects[0],
            *mode);
        s.colour = glm::vec3(0.7f);
        s.opacity = 0.6f;
        plane.clipped_style = s;
    }
    scene.clip_planes.push_back(std::move(plane));
    return {};
}

bool parse_view(const CommandLine& cl, instruments::volume::Scene& scene, int& width, int& height,
                int& threads) {
    if (auto t = cl.value("threads");
        t && (!parse_number(std::string_view(*t), threads) || threads < 1 || threads > 256)) {
        print_usage_error(kVolume, "--threads must be a number from 1 to 256");
        return false;
    }
    if (auto s = cl.value("size")) {
        const auto wh = split(*s, 'x');
        if (wh.size() != 2 || !parse_number(wh[0], width) || !parse_number(wh[1], height) ||
            width < 1 || height < 1 || width > 16384 || height > 16384) {
            print_usage_error(kVolume, "--size must be WIDTHxHEIGHT, as in 512x512");
            return false;
        }
    }
    float number = 0;
    for (auto [key, target] :
         {std::pair{"yaw", &scene.camera.yaw_deg}, std::pair{"pitch", &scene.camera.pitch_deg},
          std::pair{"zoom", &scene.camera.zoom}, std::pair{"step", &scene.step}})
        if (auto v = cl.value(key)) {
            if (!parse_number(std::string_view(*v), number) || !std::isfinite(number) ||
                (number <= 0 &&
                 (key == std::string_view("zoom") || key == std::string_view("step")))) {
                print_usage_error(kVolume, fmt::format("--{} must be a number{}", key,
                                                       key == std::string_view("zoom") ||
                                                               key == std::string_view("step")
                                                           ? " above 0"
                                                           : ""));
                return false;
            }
            *target = number;
        }
    return true;
}

int write_image(const instruments::volume::RenderVolume& rv,
                const instruments::volume::Scene& scene, int width, int height, int threads,
                const std::string& out, const std::string& what) {
    instruments::volume::Image image;
    const instruments::volume::RenderStats stats =
        instruments::volume::render(rv, scene, width, height, image, {.threads = threads});
    if (const auto written =
            instruments::volume::write_png(out, image.width, image.height, image.rgba);
        !written) {
        fmt::print(stderr, "fovea volume: {}\n", written.error().str());
        return kInputError;
    }
    fmt::print("{}: {}x{}x{} voxels, {} objects -> {} ({}x{}, {} samples, {} positions skipped)\n",
               what, rv.dims().x, rv.dims().y, rv.dims().z, rv.objects().size(), out, width, height,
               stats.samples, stats.positions_skipped);
    return kOk;
}

// --project: the [volume] of a project with its focus/context styles at given DOIs.
int render_project(const CommandLine& cl) {
    const auto out = cl.value("out");
    if (!out) {
        print_usage_error(kVolume, "--out IMG.png is required");
        return kUsageError;
    }
    instruments::volume::Scene scene;
    int width = 512, height = 512, threads = 2;
    if (!parse_view(cl, scene, width, height, threads)) return kUsageError;
    const std::string file = *cl.value("project");
    auto project = runtime::load_project(file);
    if (!project) {
        fmt::print(stderr, "{}", project.error().str());
        return kInputError;
    }
    if (!project->volume) {
        fmt::print(stderr, "{}: error: the project has no [volume] section\n", file);
        return kInputError;
    }
    auto setup = setup_volume(*project->volume, threads);
    if (!setup) {
        fmt::print(stderr, "{}\n", setup.error());
        return kInputError;
    }
    const instruments::volume::RenderVolume& rv = *setup->volume;
    instruments::volume::FocusContext& fc = *setup->focus_context;
    for (const std::string& spec : cl.values("doi")) {
        const auto eq = spec.rfind('=');
        float doi = 0;
        if (eq == std::string::npos || !parse_number(std::string_view(spec).substr(eq + 1), doi) ||
            doi < 0 || doi > 1) {
            print_usage_error(
                kVolume, fmt::format("--doi {}: expected NAME=DOI with DOI from 0 to 1", spec));
            return kUsageError;
        }
        const std::string name = spec.substr(0, eq);
        bool matched = false;
        for (std::size_t o = 0; o < fc.size(); ++o) {
            const auto& sig = fc.signals(static_cast<int>(o));
            if (rv.find_object(name) == static_cast<int>(o) ||
                std::find(sig.begin(), sig.end(), name) != sig.end()) {
                fc.set_doi(static_cast<int>(o),
                           std::max(doi, fc.doi(static_cast<int>(o))));  // fuzzy OR of signals
                matched = true;
            }
        }
        if (!matched) {
            print_usage_error(
                kVolume,
                fmt::format("--doi {}: '{}' is neither an object nor a linked signal", spec, name));
            return kUsageError;
        }
    }
    // Settle the transitions: the picture after the DOI has been held for a while.
    fc.step(0);
    fc.step(10'000'000'000);
    scene.looks = fc.looks();
    scene.global = setup->global;
    return write_image(rv, scene, width, height, threads, *out, file);
}

}  // namespace

int cmd_volume(std::span<char* const> args) {
    const auto cl = parse_command_line(args, kVolume);
    if (!cl) return kUsageError;
    if (cl->has("help")) {
        fmt::print("usage: {}\n", kVolume.usage);
        return kOk;
    }
    if (cl->value("project")) return render_project(*cl);
    if (cl->positional.size() != 1) {
        print_usage_error(kVolume,
                          cl->positional.empty() ? "no volume given" : "give exactly one volume");
        return kUsageError;
    }
    const auto out = cl->value("out");
    if (!out) {
        print_usage_error(kVolume, "--out IMG.png is required");
        return kUsageError;
    }
    auto usage = [&](std::string message) {
        print_usage_error(kVolume, message);
        return kUsageError;
    };
    instruments::volume::VolumeSource source;
    source.volume = cl->positional[0];
    source.labels = cl->value("labels").value_or("");
    source.label_table = cl->value("label-table").value_or("");
    if (auto t = cl->value("threshold"))
        for (std::string_view v : split(*t, ',')) {
            float x = 0;
            if (!parse_number(v, x))
                return usage(fmt::format("--threshold: '{}' is not a number", v));
            if (!source.thresholds.empty() && x <= source.thresholds.back())
                return usage("--threshold: values must be ascending");
            source.thresholds.push_back(x);
        }
    if (auto g = cl->value("gradients")) {
        if (*g == "central")
            source.build.gradients = instruments::volume::GradientEstimator::CentralDifferences;
        else if (*g != "regression")
            return usage("--gradients must be regression or central");
    }
    int threads = 2, width = 512, height = 512;
    instruments::volume::Scene scene;
    if (!parse_view(*cl, scene, width, height, threads)) return kUsageError;
    source.build.threads = threads;
    if (auto g = cl->value("global")) {
        const auto mode = instruments::volume::parse_global_mode(*g);
        if (!mode) return usage("--global must be dvr or mip");
        scene.global = *mode;
    }

    auto vol = instruments::volume::open_volume(source);
    if (!vol) {
        fmt::print(stderr, "{}\n", vol.error());
        return kInputError;
    }
    const instruments::volume::RenderVolume& rv = **vol;
    const instruments::volume::Scene defaults =
        instruments::volume::default_scene(rv, instruments::volume::LocalMode::Dvr);
    scene.looks = defaults.looks;
    for (const std::string& spec : cl->values("style"))
        if (std::string e = apply_style(rv, scene, spec); !e.empty()) return usage(e);
    if (std::string e = apply_clip(rv, scene, *cl); !e.empty()) return usage(e);

    return write_image(rv, scene, width, height, threads, *out, source.volume);
}

}  // namespace fovea::runtime::app
