// sfm::InitOptions: Check() names the field that is out of range; the choices round-trip.
#include "core/sfm/init_options.hpp"

#include <gtest/gtest.h>

#include "core/common/error.hpp"

namespace prism3d::sfm {
namespace {

std::string check_message(const InitOptions& o) {
  try {
    o.Check();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(InitOptions, DefaultsPass) { EXPECT_EQ(check_message(InitOptions{}), ""); }

TEST(InitOptions, CheckNamesTheBadField) {
  InitOptions o;
  o.flow.grid_spacing = 1;
  EXPECT_EQ(check_message(o), "init option flow.grid_spacing: must be >= 2, got 1");
  o = {};
  o.flow.max_side = 20;
  EXPECT_NE(check_message(o).find("flow.max_side"), std::string::npos);
  o = {};
  o.retries.resolutions = -1;
  EXPECT_NE(check_message(o).find("retries.resolutions"), std::string::npos);
  o = {};
  o.view_graph.sequence_offsets = {1, 0};
  EXPECT_NE(check_message(o).find("view_graph.sequence_offsets"), std::string::npos);
  o = {};
  o.features.weight = 0;
  EXPECT_NE(check_message(o).find("features.weight"), std::string::npos);
  o = {};
  o.heavy_blur.error_px = -1;
  EXPECT_NE(check_message(o).find("heavy_blur.error_px"), std::string::npos);
  o = {};
  o.flow.dis_preset = 3;
  EXPECT_NE(check_message(o).find("flow.dis_preset"), std::string::npos);
  o = {};
  o.reconstruction.camera_model = math::CameraModel::kOpenCV;
  EXPECT_NE(check_message(o).find("reconstruction.camera_model"), std::string::npos);
  o = {};
  o.threads = -2;
  EXPECT_NE(check_message(o).find("threads"), std::string::npos);
}

TEST(InitOptions, ChoicesRoundTrip) {
  for (auto m : {InitMethod::kBuiltin, InitMethod::kColmap, InitMethod::kImport})
    EXPECT_EQ(parse_init_method(to_string(m)), m);
  for (auto p : {HeavyPass::kBlurPaths, HeavyPass::kPresmooth}) EXPECT_EQ(parse_heavy_pass(to_string(p)), p);
  for (auto v : {ViewGraphMode::kSequential, ViewGraphMode::kUnordered})
    EXPECT_EQ(parse_view_graph_mode(to_string(v)), v);
  for (auto c : {math::CameraModel::kPinhole, math::CameraModel::kSimpleRadial})
    EXPECT_EQ(parse_init_camera_model(init_camera_model_name(c)), c);
  EXPECT_THROW(parse_heavy_pass("blur"), Error);
  EXPECT_THROW(parse_init_method("vggsfm"), Error);
}

TEST(InitOptions, ZeroThreadsMeansAllCores) {
  InitOptions o;
  EXPECT_EQ(init_threads(o), 2);
  o.threads = 0;
  EXPECT_GE(init_threads(o), 1);
}

TEST(InitOptions, DescribeNamesWhatTheSfmRunsWith) {
  InitOptions o;
  o.threads = 1;
  o.heavy_blur.pass = HeavyPass::kPresmooth;
  const std::string d = describe(o);
  EXPECT_NE(d.find("threads=1 "), std::string::npos) << d;
  EXPECT_NE(d.find("heavy_blur.pass=presmooth"), std::string::npos) << d;
}

}  // namespace
}  // namespace prism3d::sfm
