#pragma once
// Helpers for the end-to-end reliability tests: a tiny scene folder on disk (images + COLMAP
// model, from the trainer fixtures), running the real `prism3d` executable as a child process,
// and a scratch directory per test.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <random>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/render/gaussians.hpp"

namespace prism3d::reliability {
namespace fs = std::filesystem;

// The executable of this build; PRISM3D_EXE overrides it (to test another build's binary).
inline fs::path prism3d_exe() {
  if (const char* e = std::getenv("PRISM3D_EXE"); e && *e) return e;
  return fs::path(PRISM3D_BINARY_DIR) / "app" / "prism3d";
}

class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name() : "rel";
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / ("prism3d_rel_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& s) const { return path_ / s; }

 private:
  fs::path path_;
};

inline void write_text(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::error_code ec;
  fs::remove(p, ec);
  std::ofstream(p, std::ios::binary) << s;
}
inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// SCENE/images/v*.png and SCENE/sparse/0 (binary, one PINHOLE camera, points without tracks):
// random Gaussians in front of VIEWS cameras, each image the mean of 5 renders along a short
// sideways motion (a blurry input with a known answer). Built from render + io only, so that this
// test does not need the trainer library.
inline io::ColmapModel make_tiny_scene(const fs::path& scene, int views = 3, int width = 48, int height = 32) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  const int n = 150;
  render::Gaussians g;
  g.resize(n);
  g.set_zero();
  io::ColmapModel m;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(1.2 * U(rng), 0.8 * U(rng), 4 + 0.5 * U(rng));
    const std::array<std::uint8_t, 3> rgb{static_cast<std::uint8_t>(128 + 120 * U(rng)),
                                          static_cast<std::uint8_t>(128 + 120 * U(rng)),
                                          static_cast<std::uint8_t>(128 + 120 * U(rng))};
    for (int k = 0; k < 3; ++k) {
      g.means[i * 3 + k] = static_cast<float>(p[k]);
      g.log_scales[i * 3 + k] = std::log(0.12f);
      g.sh0[i * 3 + k] = (rgb[k] / 255.0f - 0.5f) / 0.28209479f;
    }
    g.quats[i * 4] = 1;
    g.opacity_logits[i] = std::log(0.8f / 0.2f);
    io::ColmapPoint3D pt;
    pt.point3d_id = static_cast<std::uint64_t>(i + 1);
    pt.xyz = p + Eigen::Vector3d(0.02 * U(rng), 0.02 * U(rng), 0.02 * U(rng));
    pt.rgb = rgb;
    m.points[pt.point3d_id] = pt;
  }
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = width;
  cam.height = height;
  cam.params = {40.0, 40.0, width / 2.0, height / 2.0};
  m.cameras[1] = cam;
  fs::create_directories(scene / "images");
  auto rast = render::make_rasterizer(render::Backend::kCpu, 1);
  for (int v = 0; v < views; ++v) {
    io::Image img;
    img.width = width;
    img.height = height;
    img.data.assign(static_cast<size_t>(width) * height * 3, 0.0f);
    const int sub = 5;
    for (int s = 0; s < sub; ++s) {
      render::Camera rc;
      rc.width = width;
      rc.height = height;
      rc.fx = rc.fy = 40;
      rc.cx = width / 2.0;
      rc.cy = height / 2.0;
      // Camera centre at (0.15 v + blur offset, 0, 0), identity rotation: t = -centre.
      rc.t = Eigen::Vector3d(-(0.15 * v + 0.04 * (s - (sub - 1) / 2.0)), 0, 0);
      const render::Render r = rast->forward(g, rc, {});
      for (size_t i = 0; i < r.color.size(); ++i) img.data[i] += r.color[i] / sub;
    }
    io::ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(v + 1);
    im.camera_id = 1;
    im.name = "v" + std::to_string(v) + ".png";
    im.tvec = Eigen::Vector3d(-0.15 * v, 0, 0);
    io::write_image(scene / "images" / im.name, img);
    m.images[im.image_id] = im;
  }
  io::write_colmap_model_binary(m, scene / "sparse" / "0");
  return m;
}

struct ChildResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string output;  // stdout + stderr
};

// Starts `prism3d ARGS...` with stdout+stderr to LOG; returns the pid. max_file_bytes > 0 limits
// the size of any file the child writes (RLIMIT_FSIZE, SIGXFSZ ignored): writes beyond it fail
// with EFBIG, as on a full disk.
inline pid_t spawn_prism3d(const std::vector<std::string>& args, const fs::path& log, long max_file_bytes = 0) {
  std::vector<std::string> argv_s{prism3d_exe().string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "wb");
    if (f) {
      ::dup2(::fileno(f), 1);
      ::dup2(::fileno(f), 2);
    }
    if (max_file_bytes > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      rlimit rl{static_cast<rlim_t>(max_file_bytes), static_cast<rlim_t>(max_file_bytes)};
      ::setrlimit(RLIMIT_FSIZE, &rl);
    }
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

inline ChildResult wait_child(pid_t pid, const fs::path& log) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  ChildResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.output = read_text(log);
  return r;
}

inline ChildResult run_prism3d(const std::vector<std::string>& args, const fs::path& log, long max_file_bytes = 0) {
  return wait_child(spawn_prism3d(args, log, max_file_bytes), log);
}

}  // namespace prism3d::reliability
