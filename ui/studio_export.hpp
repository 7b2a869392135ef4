#pragma once
// What the studio's Export panel writes, from a trainer snapshot: the scene with the
// (non-destructive) crop box applied, deblurred images, exposure trajectories, fly-through videos.
#include <filesystem>
#include <string>

#include "core/io/image.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "core/train/snapshot.hpp"
#include "ui/scene/flythrough_job.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

// The Gaussians whose means lie inside the box (all of them when the box is disabled).
render::Gaussians apply_crop(const render::Gaussians& g, const CropBox& box);

// A sharp render of g from cam: the CPU rasterizer when the build has it, else the GL splats
// (current GL context needed), which the golden tests hold to the same picture.
io::Image render_sharp_view(const render::Gaussians& g, int sh_degree, const render::Camera& cam);

// Every image's n virtual poses as TUM lines, t = image index + u_k: the format of a run's
// trajectories.tum, so a snapshot taken mid-training compares with the final one.
std::string trajectories_tum(const train::Snapshot& snap);

// Renders every training image at mid-exposure (u = 0.5, the deblurred output) at training
// resolution into dir/NAME.png, each written atomically; the crop box applies. Returns the count.
int export_deblurred(const train::Snapshot& snap, const CropBox& crop, const std::filesystem::path& dir);

// Starts rendering the state's camera path of snap's Gaussians (crop box applied) into
// state.video_path on job's thread. Throws prism3d::Error when there is no path or no scene yet.
void start_flythrough_video(const train::Snapshot& snap, const StudioState& state, FlythroughJob& job);

}  // namespace prism3d::ui
