#include "core/synth/photo_blur.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/colour.hpp"
#include "core/io/file_extension.hpp"
#include "core/io/image_mat.hpp"
#include "core/io/scene.hpp"

namespace prism3d::synth {
namespace fs = std::filesystem;

cv::Point2d KernelPath::at(double u) const { return (1 - u) * (1 - u) * p0 + 2 * u * (1 - u) * p1 + u * u * p2; }

KernelPath random_kernel_path(std::mt19937& rng, double length, double bend) {
  std::uniform_real_distribution<double> U(0, 1);
  const double angle = 2 * M_PI * U(rng), push = (2 * U(rng) - 1) * bend * length;
  const cv::Point2d d(std::cos(angle), std::sin(angle)), n(-d.y, d.x);
  // B(½) = (p0 + 2 p1 + p2) / 4 = 0: ends at ±L/2 along d pushed by `push`, control point −push.
  KernelPath k;
  k.p0 = -0.5 * length * d + push * n;
  k.p2 = 0.5 * length * d + push * n;
  k.p1 = -push * n;
  return k;
}

cv::Mat rasterize_kernel(const KernelPath& path) {
  double reach = 0;
  constexpr int kSamples = 4000;
  for (int i = 0; i <= 16; ++i) reach = std::max(reach, cv::norm(path.at(i / 16.0)));
  const int R = int(std::ceil(reach)) + 2, S = 2 * R + 1;
  cv::Mat k = cv::Mat::zeros(S, S, CV_32F);
  for (int i = 0; i < kSamples; ++i) {
    const cv::Point2d b = path.at((i + 0.5) / kSamples);
    const double x = b.x + R, y = b.y + R;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = float(x - x0), fy = float(y - y0);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    k.at<float>(y0, x0 + 1) += fx * (1 - fy);
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  return k / cv::sum(k)[0];
}

io::Image blur_in_linear_light(const io::Image& srgb, const cv::Mat& kernel) {
  io::Image lin = io::to_linear(srgb);
  cv::Mat m(lin.height, lin.width, CV_32FC3, lin.data.data());
  cv::Mat blurred;
  cv::filter2D(m, blurred, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  blurred.copyTo(m);
  return io::to_srgb(lin);
}

namespace {

// The original's APP1 segments (EXIF, XMP) spliced in after the new file's start-of-image marker.
std::string with_app1_of(const std::string& original, const std::vector<unsigned char>& encoded) {
  std::string out(encoded.begin(), encoded.end());
  std::string app1;
  size_t pos = 2;
  while (pos + 4 <= original.size() && static_cast<unsigned char>(original[pos]) == 0xFF) {
    const unsigned marker = static_cast<unsigned char>(original[pos + 1]);
    if (marker == 0xDA || marker == 0xD9) break;
    const size_t len =
        (size_t(static_cast<unsigned char>(original[pos + 2])) << 8) | static_cast<unsigned char>(original[pos + 3]);
    if (len < 2 || pos + 2 + len > original.size()) break;
    if (marker == 0xE1) app1 += original.substr(pos, 2 + len);
    pos += 2 + len;
  }
  out.insert(2, app1);
  return out;
}

}  // namespace

PhotoBlurResult blur_photo_folder(const fs::path& photos, const fs::path& out, const PhotoBlurOptions& o) {
  if (!(o.length_px >= 0) || o.length_px > 2000) throw Error("--length: expected 0..2000 px");
  if (!(o.bend >= 0) || o.bend > 2) throw Error("--bend: expected 0..2");
  if (!fs::is_directory(photos)) throw Error(photos.string() + ": not a folder of photos");
  const std::vector<fs::path> files = io::list_images(photos);
  if (files.empty()) throw Error(photos.string() + ": no PNG or JPEG photos in it");
  fs::create_directories(out / "images");
  fs::create_directories(out / "gt" / "sharp");
  std::mt19937 rng(o.seed);
  PhotoBlurResult result;
  Progress bar("blur", long(files.size()), o.quiet);
  for (const fs::path& f : files) {
    const std::string bytes = io::read_file_bytes(f);
    const cv::Mat buf(1, int(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    const bool jpeg = io::lowercase_extension(f) != ".png";
    // The stored pixels, not the displayed ones: the copied EXIF Orientation keeps describing them.
    cv::Mat bgr = cv::imdecode(buf, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
    if (bgr.empty()) throw Error(f.string() + ": cannot decode the photo");
    io::Image img;
    img.width = bgr.cols;
    img.height = bgr.rows;
    img.data.resize(size_t(img.width) * img.height * 3);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    rgb.convertTo(cv::Mat(img.height, img.width, CV_32FC3, img.data.data()), CV_32F, 1.0 / 255.0);
    const KernelPath path = random_kernel_path(rng, o.length_px, o.bend);
    const io::Image blurred = blur_in_linear_light(img, rasterize_kernel(path));
    const cv::Mat b8 = io::to_bgr_mat(blurred);
    std::vector<unsigned char> enc;
    if (jpeg) {
      cv::imencode(".jpg", b8, enc, {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality});
      io::write_file_atomic(out / "images" / f.filename(), with_app1_of(bytes, enc));
    } else {
      cv::imencode(".png", b8, enc);
      io::write_file_atomic(out / "images" / f.filename(), std::string(enc.begin(), enc.end()));
    }
    io::write_file_atomic(out / "gt" / "sharp" / f.filename(), bytes);
    char line[256];
    std::snprintf(line, sizeof line, "%s p0 %.2f %.2f p1 %.2f %.2f p2 %.2f %.2f", f.filename().string().c_str(),
                  path.p0.x, path.p0.y, path.p1.x, path.p1.y, path.p2.x, path.p2.y);
    result.lines.push_back(line);
    bar.update(++result.photos);
  }
  bar.finish();
  std::string text =
      "# Blur path of each photo: B(u) = (1-u)^2 p0 + 2u(1-u) p1 + u^2 p2, B(1/2) = 0, in stored-image pixels\n"
      "# (x right, y down); a blurred pixel x is the mean over u of the sharp photo at x + B(u), in linear light\n";
  for (const auto& l : result.lines) text += l + "\n";
  io::write_file_atomic(out / "gt" / "blur_kernels.txt", text);
  return result;
}

}  // namespace prism3d::synth
