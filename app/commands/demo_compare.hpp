#pragma once
// The demo's picture of what deblurring did: rows of blurry input | deblurred | ground truth for
// training views of the run, and one novel view (render | ground truth), each labelled with PSNR.
#include <filesystem>

namespace prism3d::app {

// Reads SCENE/images, SCENE/gt/sharp, SCENE/gt/test/images and RUN/deblurred, RUN/novel; writes
// `out` (PNG). `views` training views spread over the names in order. Throws prism3d::Error
// naming a missing folder.
void write_compare_image(const std::filesystem::path& scene, const std::filesystem::path& run,
                         const std::filesystem::path& out, int views = 3);

}  // namespace prism3d::app
