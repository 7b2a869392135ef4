#include "core/io/video.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/file_extension.hpp"
#include "core/io/image_mat.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

// Opens a writer for the first codec that works; OpenCV's own messages about the ones that do
// not are silenced (they are expected on the way).
std::string open_writer(cv::VideoWriter& w, const fs::path& file, int width, int height, double fps) {
  const auto level = cv::utils::logging::getLogLevel();
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::string opened;
  for (const char* cc : {"avc1", "mp4v"}) {
    if (w.open(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]), fps,
               cv::Size(width, height)) &&
        w.isOpened()) {
      opened = cc;
      break;
    }
  }
  cv::utils::logging::setLogLevel(level);
  return opened;
}

void check_frame(const fs::path& path, const Image& img, int width, int height, int k) {
  if (img.width != width || img.height != height || img.data.size() != size_t(width) * height * 3)
    throw Error(path.string() + ": frame " + std::to_string(k) + " is " + std::to_string(img.width) + "x" +
                std::to_string(img.height) + ", the video is " + std::to_string(width) + "x" + std::to_string(height));
}

struct NoCodec {};  // thrown out of the atomic write: nothing is left behind

}  // namespace

bool is_video_file(const fs::path& path) {
  const std::string e = lowercase_extension(path);
  return e == ".mp4" || e == ".avi" || e == ".mkv" || e == ".mov";
}

VideoResult write_video(const fs::path& path, int width, int height, double fps,
                        const std::function<bool(Image&)>& next_frame) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw Error(path.string() + ": a video needs an even width and height, got " + std::to_string(width) + "x" +
                std::to_string(height));
  if (!(fps > 0)) throw Error(path.string() + ": the frame rate must be positive");
  if (!is_video_file(path)) throw Error(path.string() + ": not a video file name (.mp4, .avi, .mkv or .mov)");
  VideoResult result;
  result.width = width;
  result.height = height;
  Image img;
  try {
    write_file_atomic_via(path, [&](const fs::path& temp) {
      // FFmpeg picks the container from the extension: the temporary name keeps it.
      const fs::path file = temp.string() + path.extension().string();
      cv::VideoWriter w;
      result.codec = open_writer(w, file, width, height, fps);
      if (result.codec.empty()) {
        std::error_code ec;
        fs::remove(file, ec);
        throw NoCodec{};
      }
      try {
        while (next_frame(img)) {
          check_frame(path, img, width, height, result.frames);
          w.write(to_bgr_mat(img));
          ++result.frames;
        }
      } catch (...) {
        w.release();
        std::error_code ec;
        fs::remove(file, ec);
        throw;
      }
      w.release();
      std::error_code ec;
      fs::rename(file, temp, ec);
      if (ec) throw Error(path.string() + ": cannot rename the temporary video: " + ec.message());
      result.video = true;
    });
    return result;
  } catch (const NoCodec&) {
  }
  // No codec opened: the frames as a PNG sequence.
  result.frames_dir = path.parent_path() / (path.stem().string() + "_frames");
  fs::create_directories(result.frames_dir);
  while (next_frame(img)) {
    check_frame(path, img, width, height, result.frames);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", result.frames++);
    write_image(result.frames_dir / name, img);
  }
  return result;
}

VideoInfo read_video_info(const fs::path& path) {
  if (!fs::exists(path)) throw Error(path.string() + ": no such video file");
  cv::VideoCapture cap(path.string(), cv::CAP_FFMPEG);
  if (!cap.isOpened()) throw Error(path.string() + ": cannot open the video (OpenCV/FFmpeg)");
  VideoInfo info;
  cv::Mat frame;
  while (cap.read(frame)) {
    if (info.frames == 0) info.width = frame.cols, info.height = frame.rows;
    ++info.frames;
  }
  return info;
}

}  // namespace prism3d::io
