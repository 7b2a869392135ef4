// libFuzzer target: the scene-folder loader. Two fixed 8x6 images; the input supplies
// scene.json, events/exposures.txt, gt/subframes.txt and poses_bounds.npy (packed with kSplit;
// an empty part means the file is absent).
#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "core/io/scene.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {
void put_or_remove(const std::string& name, std::string_view bytes) {
  if (bytes.empty()) {
    std::error_code ec;
    std::filesystem::remove(prism3d::fuzz::scratch_dir() / name, ec);
  } else {
    prism3d::fuzz::write_scratch(name, bytes);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  static const bool images_ready = [] {
    io::Image im;
    im.width = 8;
    im.height = 6;
    im.data.assign(8 * 6 * 3, 0.5f);
    std::filesystem::create_directories(fuzz::scratch_dir() / "scene/images");
    io::write_image(fuzz::scratch_dir() / "scene/images/a.png", im);
    io::write_image(fuzz::scratch_dir() / "scene/images/b.png", im);
    fuzz::write_scratch("scene/events/events.txt", "0 1 1 1\n");
    return true;
  }();
  (void)images_ready;
  const auto parts = fuzz::split_parts(fuzz::as_view(data, size), 4);
  put_or_remove("scene/scene.json", parts[0]);
  put_or_remove("scene/events/exposures.txt", parts[1]);
  put_or_remove("scene/gt/subframes.txt", parts[2]);
  put_or_remove("scene/poses_bounds.npy", parts[3]);
  try {
    io::load_scene(fuzz::scratch_dir() / "scene");
  } catch (const Error&) {
  }
  return 0;
}
