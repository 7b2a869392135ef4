// Scripted input in a real GLFW window: a private Xvfb server, `prism3d view` on a small
// synthetic scene folder with a live trainer, xdotool clicks and keys. The effect is read back
// from what the studio saw in the trainer's snapshots (`view --state-log`), never from timing:
// every wait polls for a state with a generous deadline, so a loaded 2-core CI machine only
// makes it slower. Skipped when Xvfb, xdotool or the prism3d binary is missing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace prism3d::ui::test {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool have_program(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

// `sh -c "exec CMD"` in a child; with a pipe on fd 3 when pipe_fd3 is given (Xvfb -displayfd).
pid_t spawn(const std::string& cmd, int* pipe_fd3 = nullptr) {
  int fds[2] = {-1, -1};
  if (pipe_fd3 && pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    if (pipe_fd3) {
      close(fds[0]);
      if (fds[1] != 3) {
        dup2(fds[1], 3);
        close(fds[1]);
      }
    }
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  if (pipe_fd3) {
    close(fds[1]);
    *pipe_fd3 = fds[0];
  }
  return pid;
}

// Waits for pid up to timeout_s; returns its exit status, or -1 (and kills it) on timeout.
int wait_exit(pid_t pid, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

bool poll_until(double timeout_s, const std::function<bool()>& done) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return done();
}

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
};
struct StateLine {
  std::string state;
  int iteration = 0, image = 0, playing = 0, selected = 0;
  float u = 0;
};
struct Log {
  std::map<std::string, Rect> rects;
  std::vector<StateLine> states;
};

Log read_log(const fs::path& file) {
  Log log;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string kind;
    ss >> kind;
    if (kind == "rect") {
      std::string name;
      Rect r;
      if (ss >> name >> r.x >> r.y >> r.w >> r.h) log.rects[name] = r;
    } else if (kind == "state") {
      StateLine s;
      std::string k1, k2, k3, k4, k5;
      if (ss >> s.state >> k1 >> s.iteration >> k2 >> s.image >> k3 >> s.u >> k4 >> s.playing >> k5 >> s.selected)
        log.states.push_back(s);
    }
  }
  return log;
}

class StudioWindowInput : public ::testing::Test {
 protected:
  void SetUp() override {
    exe_ = fs::path(PRISM3D_BINARY_DIR) / "app" / "prism3d";
    if (!fs::exists(exe_)) GTEST_SKIP() << exe_ << " not built";
    if (!have_program("Xvfb") || !have_program("xdotool")) GTEST_SKIP() << "needs Xvfb and xdotool (scripts/setup.sh)";
    dir_ = fs::path(PRISM3D_BINARY_DIR) / "ui_input_test";
    fs::create_directories(dir_);
    // A private X server, so windows of tests running in parallel cannot take the clicks.
    int fd = -1;
    xvfb_ = spawn("Xvfb -displayfd 3 -screen 0 1100x760x24 -nolisten tcp", &fd);
    ASSERT_GT(xvfb_, 0);
    std::string number;
    fcntl(fd, F_SETFL, O_NONBLOCK);
    poll_until(60, [&] {
      char buf[32];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) number.append(buf, size_t(n));
      return number.find('\n') != std::string::npos;
    });
    close(fd);
    ASSERT_NE(number.find('\n'), std::string::npos) << "Xvfb did not report its display number";
    display_ = ":" + number.substr(0, number.find('\n'));
  }

  void TearDown() override {
    if (view_ > 0) {
      kill(view_, SIGKILL);
      waitpid(view_, nullptr, 0);
    }
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      wait_exit(xvfb_, 20);
    }
  }

  int run(const std::string& cmd) { return std::system(("DISPLAY=" + display_ + " " + cmd).c_str()); }
  std::string env() const { return "env DISPLAY=" + display_ + " "; }  // `exec VAR=x cmd` is not valid sh

  void click(const Rect& r, float fx, float fy) {
    const int x = int(r.x + fx * r.w), y = int(r.y + fy * r.h);
    // Move first and let the studio draw a frame there, so ImGui sees the hover before the press.
    run("xdotool mousemove --window " + window_ + " " + std::to_string(x) + " " + std::to_string(y));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    run("xdotool mousemove --window " + window_ + " " + std::to_string(x) + " " + std::to_string(y) + " click 1");
  }
  void key(const std::string& name) { run("xdotool key " + name); }

  // Repeats `act` (a click or key that is harmless to repeat while the wanted state is absent)
  // until the last logged state satisfies `want`.
  bool act_until(const std::function<void()>& act, const std::function<bool(const StateLine&)>& want, int tries = 4,
                 double wait_s = 45) {
    for (int t = 0; t < tries; ++t) {
      act();
      if (poll_until(wait_s, [&] {
            const Log log = read_log(log_);
            return !log.states.empty() && want(log.states.back());
          }))
        return true;
    }
    return false;
  }

  fs::path exe_, dir_, log_;
  std::string display_, window_;
  pid_t xvfb_ = -1, view_ = -1;
};

// The Gaussian cap keeps llvmpipe's frames short on a 2-core machine (uncapped, MCMC grows the
// scene and each software-GL frame gets slower). This test found three bugs: a pause was never
// published (the studio showed a paused trainer as running), the slider's logged rect included
// its label, and a key tapped within one event poll never reached ImGui 1.86.
TEST_F(StudioWindowInput, ClicksAndKeysDriveTrainerAndScrubber) {
  // A small scene folder (4 blurred views, 96x72) with GT poses for the oracle initialisation.
  const fs::path scene = dir_ / "scene" / "object_L5";
  if (!fs::is_directory(scene / "images")) {
    ASSERT_EQ(run(exe_.string() + " synth --out " + (dir_ / "scene").string() +
                  " --preset object --views 4 --levels 5 --test-views 1 --size 96x72 --points 400 --seed 5 --quiet"),
              0);
  }
  ASSERT_TRUE(fs::is_directory(scene / "images")) << scene;
  log_ = dir_ / "state.log";
  fs::remove(log_);
  view_ = spawn(
      env() + exe_.string() + " view " + scene.string() +
      " --backend window --size 1000x700 --init gt-oracle --iters 1000000 --cap-max 2000 --threads 1 --state-log " +
      log_.string() + " > " + (dir_ / "view.out").string() + " 2>&1");
  ASSERT_GT(view_, 0);

  // Ready: the trainer initialised and the studio drew its controls.
  ASSERT_TRUE(poll_until(300,
                         [&] {
                           const Log log = read_log(log_);
                           return log.rects.count("start") && log.rects.count("pause") && log.rects.count("u_slider") &&
                                  !log.states.empty() && log.states.back().state == "ready";
                         }))
      << "studio never showed a ready trainer; log:\n"
      << std::ifstream(log_).rdbuf();
  const std::string ids = dir_ / "window.id";
  ASSERT_EQ(run("xdotool search --sync --name 'PRISM3D Studio' > " + ids), 0);
  std::ifstream(ids) >> window_;
  ASSERT_FALSE(window_.empty());
  run("xdotool windowfocus " + window_);

  const Log ready = read_log(log_);
  const Rect start = ready.rects.at("start"), pause = ready.rects.at("pause"), slider = ready.rects.at("u_slider");

  // Click Start: the trainer runs.
  ASSERT_TRUE(act_until([&] { click(start, 0.5f, 0.5f); }, [](const StateLine& s) { return s.state == "running"; }))
      << std::ifstream(log_).rdbuf();
  // Click Pause: the trainer pauses.
  ASSERT_TRUE(act_until([&] { click(pause, 0.5f, 0.5f); }, [](const StateLine& s) { return s.state == "paused"; }))
      << std::ifstream(log_).rdbuf();
  const int paused_at = read_log(log_).states.back().iteration;

  // Click near the right end of the exposure slider: u follows the mouse.
  ASSERT_TRUE(act_until([&] { click(slider, 0.97f, 0.5f); }, [](const StateLine& s) { return s.u > 0.85f; }))
      << std::ifstream(log_).rdbuf();
  const float u_right = read_log(log_).states.back().u;
  // Left arrow: u - 0.1. (Not repeated: a second press would move it again.)
  ASSERT_TRUE(act_until([&] { key("Left"); },
                        [&](const StateLine& s) { return std::abs(s.u - (u_right - 0.1f)) < 2e-3f; }, 1, 60))
      << std::ifstream(log_).rdbuf();
  // Near the left end.
  ASSERT_TRUE(act_until([&] { click(slider, 0.02f, 0.5f); }, [](const StateLine& s) { return s.u < 0.15f; }))
      << std::ifstream(log_).rdbuf();

  // Shift + drag over the whole viewport selects Gaussians (their centres are in view); a plain
  // click elsewhere in it does not change the selection.
  ASSERT_TRUE(ready.rects.count("viewport"));
  {
    const Rect v = read_log(log_).rects.at("viewport");
    const auto at = [&](float fx, float fy) {
      return std::to_string(int(v.x + fx * v.w)) + " " + std::to_string(int(v.y + fy * v.h));
    };
    ASSERT_TRUE(act_until(
        [&] {
          run("xdotool mousemove --window " + window_ + " " + at(0.02f, 0.02f));
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          run("xdotool keydown shift mousedown 1");
          std::this_thread::sleep_for(std::chrono::milliseconds(400));
          run("xdotool mousemove --window " + window_ + " " + at(0.5f, 0.5f));
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          run("xdotool mousemove --window " + window_ + " " + at(0.98f, 0.98f));
          std::this_thread::sleep_for(std::chrono::milliseconds(400));
          run("xdotool mouseup 1 keyup shift");
        },
        [](const StateLine& s) { return s.selected > 0; }))
        << std::ifstream(log_).rdbuf();
  }

  // While paused, every logged state had the paused iteration: the trainer did not step on.
  {
    const Log log = read_log(log_);
    bool seen_pause = false;
    for (const auto& s : log.states) {
      if (s.state == "paused") seen_pause = true;
      if (seen_pause) {
        EXPECT_EQ(s.state, "paused");
        EXPECT_EQ(s.iteration, paused_at);
      }
    }
  }

  // Space resumes and pauses again; the trainer went on in between (snapshots come every few
  // iterations, so a too-short run is retried with a longer one).
  bool advanced = false;
  for (int t = 0; t < 5 && !advanced; ++t) {
    ASSERT_TRUE(act_until([&] { key("space"); }, [](const StateLine& s) { return s.state == "running"; }, 1, 60))
        << std::ifstream(log_).rdbuf();
    std::this_thread::sleep_for(std::chrono::seconds(2 + 3 * t));
    ASSERT_TRUE(act_until([&] { key("space"); }, [](const StateLine& s) { return s.state == "paused"; }, 1, 60))
        << std::ifstream(log_).rdbuf();
    advanced = read_log(log_).states.back().iteration > paused_at;
  }
  EXPECT_TRUE(advanced) << std::ifstream(log_).rdbuf();

  // Escape closes the window; view exits cleanly.
  key("Escape");
  const int rc = wait_exit(view_, 120);
  view_ = -1;
  EXPECT_EQ(rc, 0) << std::ifstream(dir_ / "view.out").rdbuf();
}

}  // namespace
}  // namespace prism3d::ui::test
