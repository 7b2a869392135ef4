#pragma once
// A scene folder (docs/formats.md#scene-folder), discovered and validated: training images in file-name order,
// the optional initial model (COLMAP sparse/ or the LLFF poses_bounds.npy, converted), events,
// ground truth and scene.json. Large data (pixels, events) is not loaded here, only located.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/events.hpp"
#include "core/io/json.hpp"

namespace prism3d::io {

enum class ModelSource { kNone, kColmap, kLlff };

struct SubframePose {
  double u = 0;                                       // position in the exposure, [0,1]
  Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();  // camera-to-world, OpenCV axes
};

struct SceneEvents {
  std::filesystem::path events_file;     // events.h5 or events.txt
  std::filesystem::path exposures_file;  // empty when absent
  std::vector<Exposure> exposures;
};

struct SceneGroundTruth {
  std::filesystem::path sharp_dir;                             // gt/sharp, empty when absent
  std::filesystem::path model_dir;                             // gt/sparse, empty when absent
  std::map<std::string, std::vector<SubframePose>> subframes;  // gt/subframes.txt, by image name
  std::vector<std::filesystem::path> test_images;              // gt/test/images, name order
  std::filesystem::path test_model_dir;                        // gt/test/sparse, empty when absent
};

struct SceneMeta {
  std::string name;
  std::string blur_level;
  std::optional<double> exposure_s;
  std::string source;
  std::string licence;
  Json raw;  // the whole scene.json
};

struct LlffExtras {
  int hold = 0;                                    // from a file named hold=N, 0 when absent
  std::vector<std::filesystem::path> test_images;  // images_test/, name order
  std::vector<std::pair<double, double>> bounds;   // near/far per image when poses_bounds.npy was used
};

struct SceneFolder {
  std::filesystem::path root;
  std::vector<std::filesystem::path> images;  // images/, file-name order
  std::vector<std::string> image_names;       // file names of `images`
  int width = 0;                              // common size of all images
  int height = 0;
  ModelSource model_source = ModelSource::kNone;
  std::filesystem::path model_dir;   // COLMAP model dir when model_source == kColmap
  std::optional<ColmapModel> model;  // loaded model (COLMAP or converted LLFF)
  std::optional<SceneEvents> events;
  std::optional<SceneGroundTruth> gt;
  std::optional<SceneMeta> meta;
  std::optional<LlffExtras> llff;  // present when poses_bounds.npy or hold=N exist
};

// Validates: images/ exists and holds readable PNG/JPEG images of one size; the model's image
// names exist in images/ (the error names the missing image); exposures name existing images;
// the ground-truth files parse. Throws prism3d::Error naming the file and what was expected.
SceneFolder load_scene(const std::filesystem::path& root);

// True when ROOT looks like a scene folder (has images/).
bool is_scene_folder(const std::filesystem::path& root);

// Sorted PNG/JPEG files of a directory (empty when it does not exist).
std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir);

// gt/subframes.txt: `NAME u tx ty tz qx qy qz qw` per line (camera-to-world).
std::map<std::string, std::vector<SubframePose>> read_subframes(const std::filesystem::path& path);

}  // namespace prism3d::io
