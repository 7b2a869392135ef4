#pragma once
// An EDI scene copy: the pseudo-sharp images of every image of a scene written into a work folder
// (images/ with the names of SCENE/images, plus edi.json), for an initialiser to run on.
#include <filesystem>

#include "core/events/edi.hpp"

namespace prism3d::events {

struct EdiSceneCopy {
  std::filesystem::path folder;  // WORK: images/ (EDI images, the names of SCENE/images) + edi.json
  double median_c = 0;           // median of the per-image thresholds (finite ones)
  int images = 0;
};

// EDI of every image of SCENE into WORK (created); throws prism3d::Error when the scene has no
// events/exposures (see deblur_scene_with_events). quiet: no progress or summary lines.
EdiSceneCopy write_edi_scene(const std::filesystem::path& scene, const std::filesystem::path& work,
                             const EdiOptions& options, bool quiet);

// A fresh folder under the system's temporary folder, for runs that keep no outputs.
std::filesystem::path temporary_edi_folder();

}  // namespace prism3d::events
