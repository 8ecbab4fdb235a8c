#include "tests/volume/vtk_peer.h"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

namespace fovea::bench {

namespace {

// An X server of our own for the bench process, stopped when the process ends.
struct PrivateXvfb {
    pid_t pid = -1;
    bool start() {
        if (const char* d = std::getenv("DISPLAY"); d && *d) return true;
        const int display = 90 + static_cast<int>(getpid() % 9);
        const std::string name = ":" + std::to_string(display);
        pid = fork();
        if (pid == 0) {
            execlp("Xvfb", "Xvfb", name.c_str(), "-screen", "0", "1024x1024x24", "-nolisten", "tcp",
                   static_cast<char*>(nullptr));
            _exit(127);
        }
        if (pid < 0) return false;
        const std::string socket = "/tmp/.X11-unix/X" + std::to_string(display);
        for (int i = 0; i < 100 && !std::filesystem::exists(socket); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!std::filesystem::exists(socket)) return false;
        setenv("DISPLAY", name.c_str(), 1);
        return true;
    }
    ~PrivateXvfb() {
        if (pid > 0) {
            kill(pid, SIGTERM);
            waitpid(pid, nullptr, 0);
        }
    }
};

PrivateXvfb& xvfb() {
    static PrivateXvfb x;
    return x;
}

}  // namespace

struct VtkPeer::Impl {
    vtkNew<vtkImageData> image;
    vtkNew<vtkFixedPointVolumeRayCastMapper> mapper;
    vtkNew<vtkVolumeProperty> property;
    vtkNew<vtkPiecewiseFunction> opacity;
    vtkNew<vtkColorTransferFunction> colour;
    vtkNew<vtkVolume> actor;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkRenderWindow> window;
    float vmin = 0, vmax = 1;
};

VtkPeer::VtkPeer(const models::volume::Volume& v, int threads) : impl_(std::make_unique<Impl>()) {
    if (!xvfb().start()) {
        error_ = "no DISPLAY and Xvfb could not be started (install xvfb: make bench-deps)";
        return;
    }
    Impl& m = *impl_;
    m.image->SetDimensions(v.dims[0], v.dims[1], v.dims[2]);
    m.image->SetSpacing(v.spacing[0], v.spacing[1], v.spacing[2]);
    // Our world puts voxel i at (i + 0.5) * spacing.
    m.image->SetOrigin(0.5 * v.spacing[0], 0.5 * v.spacing[1], 0.5 * v.spacing[2]);
    m.image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    auto* dst = static_cast<unsigned char*>(m.image->GetScalarPointer());
    for (std::size_t i = 0; i < v.voxels.size(); ++i)
        dst[i] = static_cast<unsigned char>(v.voxels[i]);
    const auto [lo, hi] = v.range();
    m.vmin = lo, m.vmax = hi;
    m.mapper->SetInputData(m.image);
    m.mapper->SetNumberOfThreads(threads);
    m.mapper->SetAutoAdjustSampleDistances(0);
    m.mapper->SetSampleDistance(
        static_cast<float>(std::min({v.spacing[0], v.spacing[1], v.spacing[2]})));
    m.mapper->SetImageSampleDistance(1.0f);
    m.property->SetScalarOpacity(m.opacity);
    m.property->SetColor(m.colour);
    m.property->SetInterpolationTypeToLinear();
    m.actor->SetMapper(m.mapper);
    m.actor->SetProperty(m.property);
    m.renderer->AddVolume(m.actor);
    m.renderer->SetBackground(0, 0, 0);
    m.window->SetOffScreenRendering(1);
    m.window->AddRenderer(m.renderer);
}

VtkPeer::~VtkPeer() = default;

void VtkPeer::configure(bool mip, bool shaded, float window_low, float window_high, float alpha,
                        const instruments::volume::View& view, int width, int height) {
    Impl& m = *impl_;
    const float range = m.vmax - m.vmin;
    m.opacity->RemoveAllPoints();
    m.colour->RemoveAllPoints();
    if (mip) {
        m.mapper->SetBlendModeToMaximumIntensity();
        m.opacity->AddPoint(m.vmin, 0.0);
        m.opacity->AddPoint(m.vmax, 1.0);
        m.colour->AddRGBPoint(m.vmin, 0, 0, 0);
        m.colour->AddRGBPoint(m.vmax, 1, 1, 1);
    } else {
        m.mapper->SetBlendModeToComposite();
        m.opacity->AddPoint(m.vmin, 0.0);
        m.opacity->AddPoint(m.vmin + window_low * range, 0.0);
        m.opacity->AddPoint(m.vmin + window_high * range, alpha);
        m.opacity->AddPoint(m.vmax, alpha);
        m.colour->AddRGBPoint(m.vmin, 0.85, 0.85, 0.85);
        m.colour->AddRGBPoint(m.vmax, 0.85, 0.85, 0.85);
    }
    m.property->SetShade(shaded ? 1 : 0);
    m.property->SetAmbient(0.25);
    m.property->SetDiffuse(0.7);
    m.property->SetSpecular(0.35);
    m.property->SetSpecularPower(24);
    m.window->SetSize(width, height);
    vtkCamera* cam = m.renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(view.centre.x, view.centre.y, view.centre.z);
    const glm::vec3 eye = view.centre - view.forward * 1000.0f;
    cam->SetPosition(eye.x, eye.y, eye.z);
    cam->SetViewUp(view.up.x, view.up.y, view.up.z);
    cam->SetParallelScale(0.5 * view.pixel_size * height);
    m.renderer->ResetCameraClippingRange();
    m.window->Render();  // first frame: VTK builds its tables here
}

void VtkPeer::render() {
    // A modified camera makes the mapper cast every ray again.
    impl_->renderer->GetActiveCamera()->Modified();
    impl_->window->Render();
}

}  // namespace fovea::bench
