#pragma once
// PRISM3D-E initialization shared by `prism3d init --events` and `prism3d train --events`: the
// EDI pseudo-sharp images of a scene written into a work folder (a scene copy whose images/ are
// the EDI images, never inside the user's scene), and the initializer run on that copy.
#include <filesystem>
#include <string>

#include "app/args.hpp"
#include "core/events/edi.hpp"
#include "core/sfm/initialize.hpp"

namespace prism3d::app {

// --edi-method exact|binned, --edi-bins N, --edi-c auto|scene|VALUE (docs/method.md#edi).
events::EdiOptions parse_edi_options(Args& a);
std::string edi_options_help();

struct EdiSceneCopy {
  std::filesystem::path folder;   // WORK: images/ (EDI images, the names of SCENE/images) + edi.json
  double median_c = 0;            // median of the per-image thresholds (finite ones)
  int images = 0;
};
// EDI of every image of SCENE into WORK (created); throws prism3d::Error when the scene has no
// events/exposures (see events::deblur_scene_with_events).
EdiSceneCopy write_edi_scene(const std::filesystem::path& scene, const std::filesystem::path& work,
                             const events::EdiOptions& options, bool quiet);

// write_edi_scene, then options.method (builtin | colmap) on WORK. The model's image names are
// those of SCENE/images, so it initializes training on the blurry images directly.
struct EventInitResult {
  EdiSceneCopy edi;
  sfm::InitResult init;
};
EventInitResult initialize_from_events(const std::filesystem::path& scene, const std::filesystem::path& work,
                                       const sfm::InitOptions& init_options, const events::EdiOptions& edi_options);

}  // namespace prism3d::app
