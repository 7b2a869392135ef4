#include "app/context/window_settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/json.hpp"

namespace prism3d::app {
namespace fs = std::filesystem;

WindowSize fit_window_size(WindowSize want, const WorkArea& area) {
  if (area.width <= 0 || area.height <= 0 || want.width <= 0 || want.height <= 0) return want;
  // Title bar and borders are outside the client size GLFW is given.
  const double max_w = 0.96 * area.width, max_h = 0.92 * area.height;
  const double shrink = std::min({1.0, max_w / want.width, max_h / want.height});
  WindowSize out{int(std::floor(want.width * shrink)), int(std::floor(want.height * shrink))};
  out.width = std::max(out.width, std::min(480, int(max_w)));
  out.height = std::max(out.height, std::min(320, int(max_h)));
  return out;
}

fs::path studio_settings_path() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return fs::path(xdg) / "prism3d" / "studio.json";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".config" / "prism3d" / "studio.json";
  return {};
}

std::optional<WindowSize> read_window_size(const fs::path& file) {
  if (file.empty() || !fs::exists(file)) return std::nullopt;
  try {
    const io::Json j = io::read_json_file(file);
    const io::Json* w = j.find("width");
    const io::Json* h = j.find("height");
    if (!w || !h || !w->is_number() || !h->is_number()) throw Error(file.string() + ": no width and height");
    const WindowSize s{int(w->as_number()), int(h->as_number())};
    if (s.width < 16 || s.height < 16 || s.width > 16384 || s.height > 16384)
      throw Error(file.string() + ": width and height must be 16..16384");
    return s;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "studio: ignoring the window settings: %s\n", e.what());
    return std::nullopt;
  }
}

void write_window_size(const fs::path& file, WindowSize size) {
  io::Json j = io::Json::object();
  j["width"] = size.width;
  j["height"] = size.height;
  io::write_file_atomic(file, io::dump_json(j) + "\n");
}

}  // namespace prism3d::app
