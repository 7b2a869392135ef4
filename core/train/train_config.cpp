#include "core/train/train_config.hpp"

#include "core/common/error.hpp"

namespace prism3d::train {

namespace {
template <class F>
void field(const io::Json& j, const char* key, F&& assign) {
  if (const io::Json* v = j.find(key)) {
    try {
      assign(*v);
    } catch (const Error& e) {
      throw Error(std::string("config key '") + key + "': " + e.what());
    }
  }
}
}  // namespace

io::Json config_to_json(const TrainConfig& c) {
  io::Json j = io::Json::object();
  j["scene"] = c.scene;
  j["out"] = c.out;
  j["iterations"] = c.iterations;
  j["downsample"] = c.downsample;
  j["virtual_views"] = c.virtual_views;
  j["traj"] = c.traj;
  j["control_points"] = c.control_points;
  j["recentre"] = c.recentre;
  j["densify"] = c.densify;
  j["cap_max"] = c.cap_max;
  j["min_init_points"] = c.min_init_points;
  j["max_gaussians"] = c.max_gaussians;
  j["max_image_mb"] = c.max_image_mb;
  j["init"] = c.init;
  j["events"] = c.events;
  j["event_loss"] = c.event_loss;
  j["event_c"] = c.event_c;
  j["event_weight"] = c.event_weight;
  j["init_model"] = c.init_model;
  j["sh_degree"] = c.sh_degree;
  j["seed"] = static_cast<double>(c.seed);
  j["threads"] = c.threads;
  j["checkpoint_every"] = c.checkpoint_every;
  j["eval_every"] = c.eval_every;
  j["publish_every"] = c.publish_every;
  j["pose_lr"] = c.pose_lr;
  j["straight_warmup"] = c.straight_warmup;
  j["nvs_pose_steps"] = c.nvs_pose_steps;
  j["bg"] = c.bg;
  return j;
}

TrainConfig config_from_json(const io::Json& j) {
  TrainConfig c;
  if (!j.is_object()) throw Error("config is not a JSON object");
  field(j, "scene", [&](const io::Json& v) { c.scene = v.as_string(); });
  field(j, "out", [&](const io::Json& v) { c.out = v.as_string(); });
  field(j, "iterations", [&](const io::Json& v) { c.iterations = static_cast<int>(v.as_int()); });
  field(j, "downsample", [&](const io::Json& v) { c.downsample = static_cast<int>(v.as_int()); });
  field(j, "virtual_views", [&](const io::Json& v) { c.virtual_views = static_cast<int>(v.as_int()); });
  field(j, "traj", [&](const io::Json& v) { c.traj = v.as_string(); });
  field(j, "control_points", [&](const io::Json& v) { c.control_points = static_cast<int>(v.as_int()); });
  field(j, "recentre", [&](const io::Json& v) { c.recentre = v.as_bool(); });
  field(j, "densify", [&](const io::Json& v) { c.densify = v.as_string(); });
  field(j, "cap_max", [&](const io::Json& v) { c.cap_max = static_cast<int>(v.as_int()); });
  field(j, "min_init_points", [&](const io::Json& v) { c.min_init_points = static_cast<int>(v.as_int()); });
  field(j, "max_gaussians", [&](const io::Json& v) { c.max_gaussians = static_cast<int>(v.as_int()); });
  field(j, "max_image_mb", [&](const io::Json& v) { c.max_image_mb = static_cast<int>(v.as_int()); });
  field(j, "init", [&](const io::Json& v) { c.init = v.as_string(); });
  field(j, "events", [&](const io::Json& v) { c.events = v.as_bool(); });
  field(j, "event_loss", [&](const io::Json& v) { c.event_loss = v.as_bool(); });
  field(j, "event_c", [&](const io::Json& v) { c.event_c = v.as_number(); });
  field(j, "event_weight", [&](const io::Json& v) { c.event_weight = v.as_number(); });
  field(j, "init_model", [&](const io::Json& v) { c.init_model = v.as_string(); });
  field(j, "sh_degree", [&](const io::Json& v) { c.sh_degree = static_cast<int>(v.as_int()); });
  field(j, "seed", [&](const io::Json& v) { c.seed = static_cast<std::uint64_t>(v.as_int()); });
  field(j, "threads", [&](const io::Json& v) { c.threads = static_cast<int>(v.as_int()); });
  field(j, "checkpoint_every", [&](const io::Json& v) { c.checkpoint_every = static_cast<int>(v.as_int()); });
  field(j, "eval_every", [&](const io::Json& v) { c.eval_every = static_cast<int>(v.as_int()); });
  field(j, "publish_every", [&](const io::Json& v) { c.publish_every = static_cast<int>(v.as_int()); });
  field(j, "pose_lr", [&](const io::Json& v) { c.pose_lr = v.as_number(); });
  field(j, "straight_warmup", [&](const io::Json& v) { c.straight_warmup = v.as_number(); });
  field(j, "nvs_pose_steps", [&](const io::Json& v) { c.nvs_pose_steps = static_cast<int>(v.as_int()); });
  field(j, "bg", [&](const io::Json& v) { c.bg = v.as_string(); });
  return c;
}

}  // namespace prism3d::train
