#include "app/commands/demo_compare.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/eval/image_metrics.hpp"
#include "core/io/image.hpp"
#include "core/io/scene.hpp"

namespace prism3d::app {
namespace fs = std::filesystem;

namespace {

constexpr int kGap = 4, kHeader = 22, kLabel = 16;

cv::Mat to_mat(const io::Image& img) {
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)
        m.at<cv::Vec3b>(y, x)[c] = static_cast<unsigned char>(std::clamp(img.pixel(x, y)[c], 0.0f, 1.0f) * 255 + 0.5f);
  return m;
}

io::Image from_mat(const cv::Mat& m) {
  io::Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.data.resize(size_t(m.cols) * m.rows * 3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      for (int c = 0; c < 3; ++c) img.pixel(x, y)[c] = m.at<cv::Vec3b>(y, x)[c] / 255.0f;
  return img;
}

double psnr_of(const io::Image& a, const io::Image& gt) {
  if (a.width != gt.width || a.height != gt.height) return 0;
  return eval::psnr(a.width, a.height, a.data.data(), gt.data.data());
}

void text(cv::Mat& canvas, const std::string& s, int x, int y, double scale = 0.42) {
  // RGB canvas: (230, 230, 230) is light grey in any channel order.
  cv::putText(canvas, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
}

void paste(cv::Mat& canvas, const io::Image& img, int x, int y, const std::string& label) {
  to_mat(img).copyTo(canvas(cv::Rect(x, y, img.width, img.height)));
  if (!label.empty()) text(canvas, label, x + 3, y + img.height + kLabel - 4, 0.38);
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& p : io::list_images(dir)) out.push_back(p.filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void write_compare_image(const fs::path& scene, const fs::path& run, const fs::path& out, int views) {
  std::vector<std::string> names;
  for (const auto& n : names_in(run / "deblurred"))
    if (fs::exists(scene / "images" / n) && fs::exists(scene / "gt" / "sharp" / n)) names.push_back(n);
  if (names.empty())
    throw Error((run / "deblurred").string() + ": no deblurred view with a blurry input and a sharp ground truth");
  std::vector<std::string> rows;
  const int n = int(names.size());
  for (int i = 0; i < std::min(views, n); ++i)
    rows.push_back(names[size_t((2 * i + 1) * n / (2 * std::min(views, n)))]);
  std::string novel;
  for (const auto& t : names_in(run / "novel"))
    if (fs::exists(scene / "gt" / "test" / "images" / t)) {
      novel = t;
      break;
    }
  const io::Image first = io::read_image(scene / "images" / rows[0]);
  const int w = first.width, h = first.height;
  const int cell_h = h + kLabel + kGap;
  const int rows_n = int(rows.size()) + (novel.empty() ? 0 : 1);
  cv::Mat canvas(kHeader + rows_n * cell_h, 3 * w + 2 * kGap, CV_8UC3, cv::Scalar(24, 24, 28));
  text(canvas, "blurry input", 4, 15, 0.45);
  text(canvas, "PRISM3D (deblurred)", w + kGap + 4, 15, 0.45);
  text(canvas, "ground truth", 2 * (w + kGap) + 4, 15, 0.45);
  char label[96];
  int y = kHeader;
  for (const auto& name : rows) {
    const io::Image blurry = io::read_image(scene / "images" / name);
    const io::Image sharp = io::read_image(run / "deblurred" / name);
    const io::Image gt = io::read_image(scene / "gt" / "sharp" / name);
    if (blurry.width != w || sharp.width != w || gt.width != w || blurry.height != h || sharp.height != h ||
        gt.height != h)
      throw Error((run / "deblurred" / name).string() + ": the images of this view differ in size");
    std::snprintf(label, sizeof label, "%s  %.2f dB", name.c_str(), psnr_of(blurry, gt));
    paste(canvas, blurry, 0, y, label);
    std::snprintf(label, sizeof label, "%.2f dB", psnr_of(sharp, gt));
    paste(canvas, sharp, w + kGap, y, label);
    paste(canvas, gt, 2 * (w + kGap), y, "");
    y += cell_h;
  }
  if (!novel.empty()) {
    const io::Image render = io::read_image(run / "novel" / novel);
    const io::Image gt = io::read_image(scene / "gt" / "test" / "images" / novel);
    if (render.width == w && render.height == h && gt.width == w && gt.height == h) {
      text(canvas, "novel view", 8, y + h / 2 - 6, 0.5);
      text(canvas, "(no input photo)", 8, y + h / 2 + 14, 0.4);
      std::snprintf(label, sizeof label, "%s  %.2f dB", novel.c_str(), psnr_of(render, gt));
      paste(canvas, render, w + kGap, y, label);
      paste(canvas, gt, 2 * (w + kGap), y, "");
    }
  }
  io::write_image(out, from_mat(canvas));
}

}  // namespace prism3d::app
