#pragma once
// VTK's CPU volume ray caster (vtkFixedPointVolumeRayCastMapper) set up like our
// renderer for the side-by-side benchmark: same voxels, transfer function, shading
// material, orthographic view and image size. Starts a private Xvfb when there is no
// display (VTK's render window needs an X server even off screen). Bench only.

#include <memory>
#include <string>

#include "instruments/volume/renderer.h"
#include "models/volume/volume.h"

namespace fovea::bench {

class VtkPeer {
  public:
    VtkPeer(const models::volume::Volume& volume, int threads);
    ~VtkPeer();
    bool ready() const { return error_.empty(); }
    const std::string& error() const { return error_; }
    // Opacity ramps from 0 at window_low to alpha at window_high (fractions of the
    // value range, per voxel length); grey colour; Phong as our default material.
    void configure(bool mip, bool shaded, float window_low, float window_high, float alpha,
                   const instruments::volume::View& view, int width, int height);
    void render();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string error_;
};

}  // namespace fovea::bench
