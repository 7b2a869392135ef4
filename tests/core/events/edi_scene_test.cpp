// deblur_scene_with_events on tiny scene folders: order, sharp frames, both event file formats
// give the same result, and clear errors for inconsistent exposures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.hpp"
#include "core/events/edi.hpp"
#include "core/events/edi_report.hpp"
#include "core/events/edi_scene.hpp"
#include "core/io/json.hpp"
#include "core/io/events.hpp"
#include "core/io/image.hpp"

namespace prism3d::events {
namespace {

namespace fs = std::filesystem;

fs::path make_scene(const std::string& tag) {
  const fs::path root = fs::path(PRISM3D_BINARY_DIR) / "test_tmp" / ("edi_scene_" + tag);
  fs::remove_all(root);
  fs::create_directories(root / "images");
  fs::create_directories(root / "events");
  const int w = 8, h = 6;
  for (const char* name : {"a.png", "b.png"}) {
    io::Image img{w, h, std::vector<float>(w * h * 3)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch) img.pixel(x, y)[ch] = 0.2f + 0.05f * x + 0.02f * ch + (name[0] == 'b') * 0.1f;
    io::write_image(root / "images" / name, img);
  }
  io::EventStream ev;
  ev.width = w;
  ev.height = h;
  auto add = [&](double t, int x, int y, int p) {
    ev.t.push_back(t);
    ev.x.push_back(x);
    ev.y.push_back(y);
    ev.p.push_back(p);
  };
  add(0.001, 2, 2, 1);
  add(0.002, 2, 2, 1);
  add(0.008, 5, 1, -1);
  add(0.5, 3, 3, 1);  // at b's instant (zero-length exposure): ignored
  io::write_events_txt(root / "events" / "events.txt", ev);
  io::write_exposures(root / "events" / "exposures.txt", {{"a.png", 0.0, 0.01}, {"b.png", 0.5, 0.5}});
  return root;
}

TEST(EdiScene, DeblursEveryImageInOrder) {
  const fs::path root = make_scene("ok");
  EdiOptions opt;
  opt.c = 0.3;
  int calls = 0;
  opt.progress = [&](int done, int total, const std::string&) {
    ++calls;
    EXPECT_EQ(total, 2);
    EXPECT_EQ(done, calls);
  };
  const EdiResult r = deblur_scene_with_events(root, opt);
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.images[0].name, "a.png");
  EXPECT_EQ(r.images[1].name, "b.png");
  EXPECT_EQ(r.images[0].events, 3u);
  EXPECT_NEAR(r.images[0].exposure_s, 0.01, 1e-12);
  const io::Image a = io::read_image(root / "images" / "a.png");
  const io::Image b = io::read_image(root / "images" / "b.png");
  EXPECT_EQ(r.images[1].image.data, b.data);  // sharp frame returned as is
  // Pixel (2,2) got two ON events early: at t_ref it is brighter than the blurry value.
  EXPECT_GT(r.images[0].image.pixel(2, 2)[1], a.pixel(2, 2)[1] + 0.005f);
  EXPECT_GT(r.images[0].image.pixel(5, 1)[1], a.pixel(5, 1)[1]);          // OFF after t_ref: brighter at t_ref
  EXPECT_NEAR(r.images[0].image.pixel(0, 0)[1], a.pixel(0, 0)[1], 1e-6);  // no events

  // The HDF5 file gives the same images.
  opt.progress = nullptr;
  const io::EventStream ev = io::read_events(root / "events" / "events.txt");
  fs::remove(root / "events" / "events.txt");
  io::write_events_h5(root / "events" / "events.h5", ev);
  const EdiResult r2 = deblur_scene_with_events(root, opt);
  ASSERT_EQ(r2.images.size(), 2u);
  for (std::size_t i = 0; i < a.data.size(); ++i)
    ASSERT_NEAR(r2.images[0].image.data[i], r.images[0].image.data[i], 1e-4);
}

TEST(EdiScene, SharedThresholdIsTheMedianOfTheEstimates) {
  const fs::path root = make_scene("share");
  EdiOptions opt;  // c estimated
  const EdiResult per_image = deblur_scene_with_events(root, opt);
  opt.share_c = true;
  const EdiResult shared = deblur_scene_with_events(root, opt);
  ASSERT_EQ(shared.images.size(), 2u);
  // b.png is a sharp frame (no estimate): the median of one estimate is a's own.
  EXPECT_DOUBLE_EQ(shared.images[0].c, per_image.images[0].c);
  EXPECT_DOUBLE_EQ(shared.images[1].c, per_image.images[0].c);
  EXPECT_GE(per_image.images[0].c, opt.c_min);
  EXPECT_LE(per_image.images[0].c, opt.c_max);
}

TEST(EdiScene, InconsistentExposuresAreClearErrors) {
  const fs::path root = make_scene("bad");
  EdiOptions opt;
  opt.c = 0.3;
  io::write_exposures(root / "events" / "exposures.txt", {{"a.png", 0.0, 0.01}, {"zzz.png", 0.5, 0.5}});
  try {
    deblur_scene_with_events(root, opt);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zzz.png"), std::string::npos) << e.what();
  }
  io::write_exposures(root / "events" / "exposures.txt", {{"a.png", 0.0, 0.01}});
  try {
    deblur_scene_with_events(root, opt);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.png"), std::string::npos) << e.what();
  }
  fs::remove(root / "events" / "exposures.txt");
  EXPECT_THROW(deblur_scene_with_events(root, opt), Error);
  fs::remove_all(root / "events");
  EXPECT_THROW(deblur_scene_with_events(root, opt), Error);
}

}  // namespace
}  // namespace prism3d::events

// The EDI scene copy an initialiser runs on (PRISM3D-E): images/ with the scene's names, edi.json,
// the median threshold; the user's scene untouched.
namespace prism3d::events {
namespace {

TEST(EdiScene, SceneCopyHoldsTheEdiImagesUnderTheSceneNames) {
  const fs::path root = make_scene("copy");
  const fs::path work = root.parent_path() / "edi_scene_copy_work";
  fs::remove_all(work);
  EdiOptions opt;
  opt.c = 0.3;
  const EdiSceneCopy copy = write_edi_scene(root, work, opt, true);
  EXPECT_EQ(copy.folder, work);
  EXPECT_EQ(copy.images, 2);
  EXPECT_DOUBLE_EQ(copy.median_c, 0.3);
  EXPECT_TRUE(fs::exists(work / "edi.json"));
  const EdiResult direct = deblur_scene_with_events(root, opt);
  for (const auto& img : direct.images) {
    ASSERT_TRUE(fs::exists(work / "images" / img.name)) << img.name;
    const io::Image written = io::read_image(work / "images" / img.name);
    EXPECT_EQ(written.width, img.image.width);
  }
  EXPECT_FALSE(fs::exists(root / "edi.json"));
  EXPECT_NE(temporary_edi_folder(), temporary_edi_folder());
}

TEST(EdiScene, ReportCarriesTheThresholdsAndTheirSpread) {
  EdiResult result;
  for (double c : {0.5, 0.1, 0.4, 0.2, 0.3}) {
    EdiImage img;
    img.name = "v" + std::to_string(static_cast<int>(c * 10)) + ".png";
    img.c = c;
    result.images.push_back(img);
  }
  const fs::path dir = fs::path(PRISM3D_BINARY_DIR) / "test_tmp" / "edi_report_spread";
  fs::remove_all(dir);
  const EdiReport rep = write_edi_report(dir / "no_scene", dir, result, EdiOptions{}, dir / "edi.json");
  EXPECT_DOUBLE_EQ(rep.median_c, 0.3);
  EXPECT_NEAR(rep.q25_c, 0.2, 1e-12);
  EXPECT_NEAR(rep.q75_c, 0.4, 1e-12);
  io::Json j = io::read_json_file(dir / "edi.json");
  EXPECT_NEAR(j["mean"]["c_q25"].as_number(), 0.2, 1e-12);
  EXPECT_NEAR(j["mean"]["c_q75"].as_number(), 0.4, 1e-12);
  EXPECT_NEAR(j["mean"]["c_min"].as_number(), 0.1, 1e-12);
  EXPECT_NEAR(j["mean"]["c_max"].as_number(), 0.5, 1e-12);
  // What a PRISM3D-E run's metrics.json copies from it.
  const EdiThresholds t = read_edi_thresholds(dir / "edi.json");
  ASSERT_EQ(t.per_image.size(), 5u);
  EXPECT_EQ(t.per_image[1].first, "v1.png");
  EXPECT_DOUBLE_EQ(t.per_image[1].second, 0.1);
  EXPECT_DOUBLE_EQ(t.median_c, 0.3);
  EXPECT_NEAR(t.q25_c, 0.2, 1e-12);
  EXPECT_NEAR(t.q75_c, 0.4, 1e-12);
  EXPECT_NEAR(t.min_c, 0.1, 1e-12);
  EXPECT_NEAR(t.max_c, 0.5, 1e-12);
}

}  // namespace
}  // namespace prism3d::events
