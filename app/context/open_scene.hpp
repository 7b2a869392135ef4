#pragma once
// What `view` and `screenshot` open: a scene folder (a live trainer, when this build has one),
// a run folder or a PLY (static), or nothing (an empty studio).
#include <memory>
#include <string>

#include "ui/scene/scene_source.hpp"

namespace prism3d::app {

// For a scene folder, train_config (when given) configures the trainer; its scene is set to path.
std::shared_ptr<ui::SceneSource> open_scene_source(const std::string& path,
                                                   const train::TrainConfig* train_config = nullptr);
// "WxH" -> {W, H}; throws prism3d::Error naming --size otherwise.
std::pair<int, int> parse_size(const std::string& text);

}  // namespace prism3d::app
