// PRISM3D-E initialisation: the initialiser on an EDI scene copy of the events.

#include "core/common/error.hpp"
#include "core/events/edi_scene.hpp"
#include "core/sfm/initialize.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;

InitResult initialize_from_events(const fs::path& scene, const InitOptions& options) {
  options.Check();
  if (options.method == InitMethod::kImport)
    throw Error("--events: an imported model is not computed from images; use --method builtin or colmap");
  const fs::path work = options.events.edi_dir.empty() ? events::temporary_edi_folder() : options.events.edi_dir;
  const events::EdiSceneCopy edi = events::write_edi_scene(scene, work, options.events.edi, options.quiet);
  InitResult r = initialize(work, options);
  r.stats.edi_median_c = edi.median_c;
  return r;
}

}  // namespace prism3d::sfm
