// libFuzzer target: the LLFF poses reader (poses_bounds.npy + optional hwf_cxcy.npy). The first
// byte picks the image count (1 to 4) and the image size; the rest is the two files packed with
// kSplit (an empty second part means hwf_cxcy.npy is absent).
#include "core/common/error.hpp"
#include "core/io/llff.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  if (size < 1) return 0;
  const std::uint8_t sel = data[0];
  const auto parts = fuzz::split_parts(fuzz::as_view(data + 1, size - 1), 2);
  fuzz::write_scratch("llff/poses_bounds.npy", parts[0]);
  std::error_code ec;
  if (parts[1].empty())
    std::filesystem::remove(fuzz::scratch_dir() / "llff/hwf_cxcy.npy", ec);
  else
    fuzz::write_scratch("llff/hwf_cxcy.npy", parts[1]);
  std::vector<std::string> names;
  for (int i = 0; i < 1 + (sel & 3); ++i) names.push_back(std::string(1, char('a' + i)) + ".png");
  static constexpr int kSizes[4][2] = {{8, 6}, {1, 1}, {6000, 4000}, {0, 0}};
  const auto& wh = kSizes[(sel >> 2) & 3];
  try {
    io::read_llff_poses(fuzz::scratch_dir() / "llff", names, wh[0], wh[1]);
  } catch (const Error&) {
  }
  return 0;
}
