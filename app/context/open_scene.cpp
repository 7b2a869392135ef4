#include "app/context/open_scene.hpp"

#include <filesystem>

#include "core/common/error.hpp"

namespace prism3d::app {
namespace fs = std::filesystem;

std::shared_ptr<ui::SceneSource> open_scene_source(const std::string& path, const train::TrainConfig* train_config) {
  if (path.empty()) return ui::make_static_source({}, 0, "(no scene)");
  const fs::path p(path);
  if (fs::is_directory(p) && fs::is_directory(p / "images") && !fs::exists(p / "point_cloud.ply")) {
    train::TrainConfig config = train_config ? *train_config : train::TrainConfig{};
    config.scene = path;
    return ui::make_trainer_source(config);
  }
  return ui::open_static_source(p);
}

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 16384 ||
      h > 16384)
    throw Error("--size: expected WxH with 16 <= W,H <= 16384, got '" + text + "'");
  return {w, h};
}

}  // namespace prism3d::app
