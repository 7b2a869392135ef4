#pragma once
// Video files through OpenCV's VideoWriter (FFmpeg backend on Debian): fly-throughs of a run.
// When no codec opens (an OpenCV built without FFmpeg), the frames go to a PNG sequence instead.
#include <filesystem>
#include <functional>
#include <string>

#include "core/io/image.hpp"

namespace prism3d::io {

struct VideoResult {
  bool video = false;                // false: the PNG sequence of frames_dir was written instead
  std::string codec;                 // the FourCC that opened ("avc1", "mp4v"), empty without video
  std::filesystem::path frames_dir;  // the fallback folder (empty when a video was written)
  int frames = 0;
  int width = 0, height = 0;  // of the frames written (a video's are even: H.264 needs it)
};

// Writes the frames that next_frame yields (it fills the image and returns true, or returns
// false at the end) to path; the container comes from its extension (.mp4, .avi, .mkv, .mov).
// Codecs tried: H.264 (avc1), then MPEG-4 part 2 (mp4v). Frames must all be width x height;
// for a video, width and height must be even. The file appears complete or not at all (written
// under a temporary name and renamed). Without any codec: path's stem + "_frames/" gets
// frame_00000.png... and the result says so. Throws prism3d::Error naming the path on failure.
VideoResult write_video(const std::filesystem::path& path, int width, int height, double fps,
                        const std::function<bool(Image&)>& next_frame);

// Reads a video back (for tests and `info`): frame count and size, decoding every frame.
struct VideoInfo {
  int frames = 0, width = 0, height = 0;
};
VideoInfo read_video_info(const std::filesystem::path& path);

// True for the extensions write_video writes as a video (.mp4, .avi, .mkv, .mov; any case).
bool is_video_file(const std::filesystem::path& path);

}  // namespace prism3d::io
