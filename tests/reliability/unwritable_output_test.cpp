// Full disks and read-only output folders as real conditions, end to end through the CLI: the
// run outputs (config.json, sparse/, checkpoint.p3d, the point_cloud.ply export, log.csv,
// trajectories, metrics) and `synth` must end with exit code 1 and one error line naming the
// file, and leave every previous file intact (byte for byte, or replaced whole by a new one that
// parses): never a torn file, never a leftover temporary.
//
// Disk full: a private tmpfs filled to the byte (root: `unshare -m` gives the child its own mount
// namespace, so nothing is mounted for anyone else and nothing is left behind); elsewhere
// RLIMIT_FSIZE (writes beyond the limit fail with EFBIG). Read-only: the folder's write bits
// removed, and as root the child drops to uid/gid 65534 with setpriv (root ignores permission
// bits). Each test prints which mechanism it used.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/io/json.hpp"
#include "core/io/ply.hpp"
#include "core/train/checkpoint.hpp"
#include "tests/reliability/reliability_util.hpp"
#include "tests/reliability/run_folder_check.hpp"

namespace prism3d::reliability {
namespace {

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

// Every regular file under dir (relative path -> bytes).
std::map<std::string, std::string> snapshot_files(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return m;
}

// What the files under dir hold on disk: hard links counted once.
std::uint64_t disk_bytes(const fs::path& dir) {
  std::set<std::pair<dev_t, ino_t>> seen;
  std::uint64_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    struct stat st {};
    if (e.is_regular_file() && ::stat(e.path().c_str(), &st) == 0 && seen.insert({st.st_dev, st.st_ino}).second)
      n += std::uint64_t(st.st_size);
  }
  return n;
}

render::Gaussians make_gaussians(std::size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1, 1);
  render::Gaussians g;
  g.resize(n);
  g.set_zero();
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) g.means[3 * i + k] = U(rng), g.log_scales[3 * i + k] = -2 + 0.1f * U(rng);
    g.quats[4 * i] = 1;
    g.opacity_logits[i] = U(rng);
  }
  return g;
}

io::ColmapModel make_tiny_model(int points) {
  io::ColmapModel m = {};
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = 64;
  cam.height = 48;
  cam.params = {40.0, 40.0, 32.0, 24.0};
  m.cameras[1] = cam;
  io::ColmapImage im;
  im.image_id = 1;
  im.camera_id = 1;
  im.name = "a.png";
  m.images[1] = im;
  for (int i = 0; i < points; ++i) {
    io::ColmapPoint3D p;
    p.point3d_id = std::uint64_t(i + 1);
    p.xyz = Eigen::Vector3d(i * 0.001, 0.5, 4);
    p.rgb = {1, 2, 3};
    m.points[p.point3d_id] = p;
  }
  return m;
}

std::uint64_t total_bytes(const std::map<std::string, std::string>& files) {
  std::uint64_t n = 0;
  for (const auto& [name, bytes] : files) n += bytes.size();
  return n;
}

// The lines of the child's output that report an error.
std::vector<std::string> error_lines(const std::string& output) {
  std::vector<std::string> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos) out.push_back(line);
  return out;
}

// The file an error line names, relative to `folder` (the text between "FOLDER/" and ':').
std::string named_file(const std::string& line, const std::string& folder) {
  const auto at = line.find(folder + "/");
  if (at == std::string::npos) return "";
  const auto start = at + folder.size() + 1;
  return line.substr(start, line.find(':', start) - start);
}

// The checks common to every failed write: exit 1 with one error line that names a file under
// `folder` and gives `reason`; every previous file is still there, and each is either
// byte-identical or replaced whole (`replaced_ok` decides); no temporary is left. Returns the
// file named.
template <class ReplacedOk>
std::string expect_clean_failure(const ChildResult& r, const std::string& folder_name, const std::string& reason,
                                 const std::map<std::string, std::string>& before,
                                 const std::map<std::string, std::string>& after, ReplacedOk replaced_ok) {
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto lines = error_lines(r.output);
  EXPECT_EQ(lines.size(), 1u) << r.output;
  std::string file;
  if (!lines.empty()) {
    EXPECT_NE(lines[0].find(reason), std::string::npos) << lines[0];
    file = named_file(lines[0], folder_name);
    EXPECT_FALSE(file.empty()) << "the error line names no file of " << folder_name << ": " << lines[0];
  }
  for (const auto& [name, bytes] : before) {
    const auto it = after.find(name);
    if (it == after.end()) {
      ADD_FAILURE() << name << ": the previous file is gone";
      continue;
    }
    if (it->second != bytes)
      EXPECT_TRUE(replaced_ok(name, it->second)) << name << ": changed, and not into a whole new file";
  }
  for (const auto& [name, bytes] : after) {
    const std::string base = fs::path(name).filename().string();
    EXPECT_FALSE(base[0] == '.' && base.find(".tmp.") != std::string::npos) << name << ": temporary file left";
  }
  return file;
}

// prism3d ARGS with every file it writes limited to `limit` bytes (RLIMIT_FSIZE, SIGXFSZ ignored);
// its output comes through a pipe, which the limit does not cut short (a log file would be).
ChildResult run_with_file_size_limit(const std::vector<std::string>& args, std::uint64_t limit) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  std::vector<std::string> argv_s{prism3d_exe().string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ChildResult r;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) r.output.append(buf, std::size_t(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

// A private tmpfs for children, when this process may mount one (root with CAP_SYS_ADMIN).
class FullDisk {
 public:
  explicit FullDisk(const Scratch& s) : mnt_(s / "mnt"), script_(s / "full_disk.sh") {
    fs::create_directories(mnt_);
    tmpfs_ =
        ::geteuid() == 0 && sh("unshare -m --propagation private sh -c 'mount -t tmpfs -o size=64k prism3d_probe " +
                               mnt_.string() + "' >/dev/null 2>&1") == 0;
    // In the child's own mount namespace: a 16 MiB tmpfs over MNT, the previous outputs copied in,
    // then a filler file leaves exactly FREE bytes (tmpfs counts whole 4 KiB pages); after the
    // command the folder is copied back out, since the tmpfs ends with the namespace.
    write_text(script_,
               "set -eu\n"
               "mnt=$1 src=$2 back=$3 free=$4 log=$5; shift 5\n"
               "mount -t tmpfs -o size=16m prism3d_full \"$mnt\"\n"
               "mkdir -p \"$mnt/out\" && cp -a \"$src/.\" \"$mnt/out/\"\n"
               "avail=$(df -B1 --output=avail \"$mnt\" | tail -n 1)\n"
               "if [ \"$avail\" -gt \"$free\" ]; then fallocate -l $((avail - free)) \"$mnt/fill\"; fi\n"
               "set +e\n"
               "\"$@\" >\"$log\" 2>&1\n"
               "rc=$?\n"
               "rm -f \"$mnt/fill\"\n"
               "mkdir -p \"$back\" && cp -a \"$mnt/out/.\" \"$back/\"\n"
               "exit $rc\n");
  }
  bool tmpfs() const { return tmpfs_; }
  const char* mechanism() const {
    return tmpfs_ ? "a private tmpfs filled to the byte (unshare -m)"
                  : "RLIMIT_FSIZE (no tmpfs: not root, or mounting is not allowed here)";
  }
  const char* reason() const { return tmpfs_ ? "No space left on device" : "File too large"; }
  // Where the command must write: the output folder, inside the tmpfs (or the copy).
  fs::path out() const { return mnt_ / "out"; }

  // In a forked child: gives it its own mount namespace with a tmpfs over MNT, creates out() and
  // a filler that leaves `free` bytes; without a tmpfs, an empty out() and a file size limit of
  // `free`. Returns what failed ("" when ready).
  std::string fill_child(std::uint64_t free) const {
    if (!tmpfs_) {
      std::error_code ec;
      fs::remove_all(out(), ec);
      fs::create_directories(out());
      ::signal(SIGXFSZ, SIG_IGN);
      rlimit rl{static_cast<rlim_t>(free), static_cast<rlim_t>(free)};
      return ::setrlimit(RLIMIT_FSIZE, &rl) == 0 ? "" : std::string("setrlimit: ") + std::strerror(errno);
    }
    if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare: ") + std::strerror(errno);
    if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      return std::string("mount --make-rprivate /: ") + std::strerror(errno);
    if (::mount("prism3d_full", mnt_.c_str(), "tmpfs", 0, "size=16m") != 0)
      return std::string("mount tmpfs: ") + std::strerror(errno);
    fs::create_directories(out());
    struct statvfs vs {};
    if (::statvfs(mnt_.c_str(), &vs) != 0) return "statvfs failed";
    const std::uint64_t avail = std::uint64_t(vs.f_bavail) * vs.f_frsize;
    if (avail > free) {
      const int fd = ::open((mnt_ / "fill").c_str(), O_CREAT | O_WRONLY, 0600);
      if (fd < 0 || ::posix_fallocate(fd, 0, off_t(avail - free)) != 0) return "cannot allocate the filler";
      ::close(fd);
    }
    return "";
  }

  // Runs prism3d ARGS on a copy of `before` at out(), with `free` bytes left (tmpfs) or a file
  // size limit of `free` bytes (RLIMIT_FSIZE); the folder as it is afterwards lands in `after`.
  ChildResult run(const fs::path& before, std::uint64_t free, const std::vector<std::string>& args,
                  const fs::path& after, const fs::path& log) const {
    fs::remove_all(after);
    if (!tmpfs_) {
      fs::remove_all(out());
      fs::create_directories(out());
      fs::copy(before, out(), fs::copy_options::recursive);
      ChildResult r = run_with_file_size_limit(args, free);
      fs::copy(out(), after, fs::copy_options::recursive);
      return r;
    }
    std::string cmd = "unshare -m --propagation private sh " + script_.string() + " " + mnt_.string() + " " +
                      before.string() + " " + after.string() + " " + std::to_string(free) + " " + log.string() + " " +
                      prism3d_exe().string();
    for (const auto& a : args) cmd += " " + a;
    const int st = std::system(cmd.c_str());
    ChildResult r;
    if (WIFEXITED(st)) r.exit_code = WEXITSTATUS(st);
    if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
    r.output = read_text(log);
    return r;
  }

 private:
  fs::path mnt_, script_;
  bool tmpfs_ = false;
};

std::vector<std::string> train_args(const fs::path& scene, const fs::path& run, int iters, int cap) {
  return {"train",
          scene.string(),
          "--out",
          run.string(),
          "--init",
          "import",
          "--iters",
          std::to_string(iters),
          "--downsample",
          "1",
          "--virtual-views",
          "2",
          "--control-points",
          "3",
          "--threads",
          "1",
          "--cap-max",
          std::to_string(cap),
          "--checkpoint-every",
          "4",
          "--nvs-pose-steps",
          "0",
          "--quiet"};
}

// Each writer of a run's files (the PLY export that `train` and the studio use, the checkpoint,
// JSON, PNG, COLMAP model) on a really full disk: in a child process, a private tmpfs holds the
// previous file and a filler leaves 16 KiB; the new, larger file cannot fit. The writer must throw
// an Error naming the file and the reason, the previous file must be byte-identical, and no
// temporary may be left. Without a tmpfs (not root) the child limits its file size instead.
TEST(FullDisk, EveryWriterKeepsThePreviousFileWhenTheDiskFills) {
  Scratch s;
  FullDisk disk(s);
  std::printf("[ disk ] full disk by %s\n", disk.mechanism());
  render::Gaussians small = make_gaussians(20), big = make_gaussians(2000);
  io::Image small_img, big_img;
  small_img.width = small_img.height = 8;
  small_img.data.assign(8 * 8 * 3, 0.5f);
  big_img.width = big_img.height = 256;
  big_img.data.resize(256 * 256 * 3);
  std::mt19937 rng(1);
  for (float& v : big_img.data) v = float(rng() % 1000) / 1000.0f;  // noise: PNG cannot shrink it
  train::CheckpointArchive small_ck, big_ck;
  small_ck.f32["x"] = std::vector<float>(10, 1.0f);
  big_ck.f32["x"] = std::vector<float>(100000, 2.0f);
  io::Json small_json = io::Json::object(), big_json = io::Json::object();
  small_json["a"] = 1;
  for (int i = 0; i < 5000; ++i) big_json["key" + std::to_string(i)] = "a value long enough to fill pages";
  io::ColmapModel small_model, big_model;
  small_model = make_tiny_model(5);
  big_model = make_tiny_model(5000);

  struct Writer {
    const char* file;
    std::function<void(const fs::path&, bool)> write;  // (path, big)
  };
  const std::vector<Writer> writers = {
      {"point_cloud.ply", [&](const fs::path& p, bool b) { io::write_gaussian_ply(p, b ? big : small); }},
      {"checkpoint.p3d", [&](const fs::path& p, bool b) { train::write_checkpoint(p, b ? big_ck : small_ck); }},
      {"metrics.json", [&](const fs::path& p, bool b) { io::write_json_file(p, b ? big_json : small_json); }},
      {"image.png", [&](const fs::path& p, bool b) { io::write_image(p, b ? big_img : small_img); }},
      {"sparse/points3D.bin",
       [&](const fs::path& p, bool b) { io::write_colmap_model_binary(b ? big_model : small_model, p.parent_path()); }},
  };
  for (const Writer& w : writers) {
    SCOPED_TRACE(w.file);
    const fs::path report = s / "report.txt";
    fs::remove(report);
    std::fflush(stdout);
    const pid_t child = ::fork();
    if (child == 0) try {
        // Reports one line: "ok", or what went wrong.
        auto done = [&](const std::string& line) {
          std::ofstream(report) << line;
          ::_exit(0);
        };
        // The previous (small) files fit in the 16 KiB; the new ones do not.
        const fs::path dir = disk.out();
        const std::string fill = disk.fill_child(16384);
        if (!fill.empty()) done("setup: " + fill);
        const fs::path path = dir / w.file;
        w.write(path, false);
        const std::string before = read_text(path);
        std::string error;
        try {
          w.write(path, true);
        } catch (const Error& e) {
          error = e.what();
        }
        if (error.empty()) done("the large write succeeded on a full disk");
        if (error.find(path.string()) == std::string::npos &&
            error.find(path.parent_path().string()) == std::string::npos)
          done("the error does not name the file: " + error);
        if (error.find(disk.reason()) == std::string::npos) done("the error does not give the reason: " + error);
        if (read_text(path) != before) done("the previous file changed");
        for (const auto& e : fs::recursive_directory_iterator(dir))
          if (e.path().filename().string().find(".tmp.") != std::string::npos)
            done("temporary left: " + e.path().string());
        done("ok " + error);
      } catch (const std::exception& e) {
        std::ofstream(report) << "not a prism3d::Error: " << e.what();
        ::_exit(0);
      }
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string line = read_text(report);
    EXPECT_EQ(line.substr(0, 3), "ok ") << line;
    std::printf("[ disk ] %s: %s\n", w.file, line.c_str());
  }
}

// The CLI on a full disk: with no space at all the first write (config.json) fails, with room for
// the small files but not the checkpoint the first checkpoint fails, and with room for everything
// the run finishes. Every previous file of the run folder survives (byte-identical or replaced
// whole), exit 1, one line.
TEST(FullDisk, TrainFailsCleanlyAndKeepsThePreviousRun) {
  ASSERT_TRUE(fs::exists(prism3d_exe())) << prism3d_exe() << " is not built";
  Scratch s;
  make_tiny_scene(s / "scene");
  FullDisk disk(s);
  std::printf("[ disk ] full disk by %s\n", disk.mechanism());
  ASSERT_EQ(run_prism3d(train_args(s / "scene", s / "old", 4, 40), s / "old.log").exit_code, 0);
  const auto old_files = snapshot_files(s / "old");
  const auto ref = run_prism3d(train_args(s / "scene", s / "ref", 8, 400), s / "ref.log");
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const auto ref_files = snapshot_files(s / "ref");
  const std::uint64_t checkpoint = ref_files.at("checkpoint.p3d").size();
  const struct {
    std::uint64_t free;
    const char* fails_on;  // null: the run finishes
  } levels[] = {{0, "config.json"}, {checkpoint / 2, "checkpoint.p3d"}, {4 * total_bytes(ref_files), nullptr}};
  for (const auto& level : levels) {
    SCOPED_TRACE("free " + std::to_string(level.free) + " bytes");
    const fs::path after = s / "after";
    const ChildResult r =
        disk.run(s / "old", level.free, train_args(s / "scene", disk.out(), 8, 400), after, s / "run.log");
    check_run_folder(after);  // every file parses: old or new, never torn
    if (!level.fails_on) {
      EXPECT_EQ(r.exit_code, 0) << r.output;
      continue;
    }
    const std::string file =
        expect_clean_failure(r, disk.out().string(), disk.reason(), old_files, snapshot_files(after),
                             [](const std::string&, const std::string&) { return true; });  // parsed above
    EXPECT_EQ(file, level.fails_on);
    std::printf("[ disk ] %llu KiB free: train stopped at %s\n", static_cast<unsigned long long>(level.free / 1024),
                file.c_str());
  }
}

// How a child writes into a folder it may not write: as root, dropped to uid/gid 65534 (root
// ignores permission bits); otherwise as this user. The folder's write bits are removed.
struct ReadOnly {
  explicit ReadOnly(const Scratch& s) : exe(s / "bin" / "prism3d") {
    // The build folder may not be reachable by uid 65534: a link (or copy) of the executable in
    // the scratch folder is.
    fs::create_directories(exe.parent_path());
    std::error_code ec;
    fs::create_hard_link(prism3d_exe(), exe, ec);
    if (ec) fs::copy_file(prism3d_exe(), exe);
    // xvfb-run's X authority file is readable by its owner only: uid 65534 gets its own copy.
    const char* xauth = std::getenv("XAUTHORITY");
    if (::geteuid() == 0 && xauth && *xauth && fs::exists(xauth)) {
      fs::copy_file(xauth, s / "xauthority");
      sh("chown 65534:65534 " + (s / "xauthority").string());
      env = "XAUTHORITY=" + (s / "xauthority").string() + " ";
    }
  }
  const char* mechanism() const {
    return ::geteuid() == 0 ? "write bits removed, run as uid/gid 65534 (setpriv)" : "write bits removed";
  }
  void make_read_only(const fs::path& dir) const {
    if (::geteuid() == 0) EXPECT_EQ(sh("chown -R 65534:65534 " + dir.string()), 0);
    EXPECT_EQ(sh("chmod -R a-w " + dir.string()), 0);
  }
  ChildResult run(const std::vector<std::string>& args, const fs::path& log) const {
    std::string cmd = ::geteuid() == 0 ? env + "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    cmd += exe.string();
    for (const auto& a : args) cmd += " " + a;
    const int st = std::system((cmd + " >" + log.string() + " 2>&1").c_str());
    ChildResult r;
    if (WIFEXITED(st)) r.exit_code = WEXITSTATUS(st);
    if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
    r.output = read_text(log);
    return r;
  }
  fs::path exe;
  std::string env;  // XAUTHORITY for the dropped user
};

TEST(ReadOnlyOutput, TrainAndResumeFailCleanlyAndKeepEveryFile) {
  ASSERT_TRUE(fs::exists(prism3d_exe())) << prism3d_exe() << " is not built";
  Scratch s;
  make_tiny_scene(s / "scene");
  ReadOnly ro(s);
  std::printf("[ read-only ] %s\n", ro.mechanism());
  const fs::path run = s / "run";
  ASSERT_EQ(run_prism3d(train_args(s / "scene", run, 8, 400), s / "a.log").exit_code, 0);
  auto cfg = read_text(run / "config.json");
  const auto at = cfg.find("\"iterations\": 8");
  ASSERT_NE(at, std::string::npos) << cfg;
  cfg.replace(at, 15, "\"iterations\": 16");  // resuming has work to do
  write_text(run / "config.json", cfg);
  const auto before = snapshot_files(run);
  ro.make_read_only(run);
  const auto same = [](const std::string&, const std::string&) { return false; };
  // Resume: everything is read (config, scene, checkpoint), then the first write fails.
  const auto resumed = ro.run({"train", "--resume", run.string(), "--quiet"}, s / "b.log");
  expect_clean_failure(resumed, run.string(), "Permission denied", before, snapshot_files(run), same);
  // A new run into the same folder: its first write is config.json.
  const auto fresh = ro.run(train_args(s / "scene", run, 8, 400), s / "c.log");
  EXPECT_EQ(expect_clean_failure(fresh, run.string(), "Permission denied", before, snapshot_files(run), same),
            "config.json");
}

std::vector<std::string> synth_args(const fs::path& out, int seed) {
  return {"synth",
          "--out",
          out.string(),
          "--preset",
          "object",
          "--views",
          "3",
          "--levels",
          "1,3",
          "--subframes",
          "5",
          "--size",
          "64x48",
          "--test-views",
          "1",
          "--points",
          "300",
          "--seed",
          std::to_string(seed),
          "--quiet"};
}

TEST(FullDisk, SynthKeepsThePreviousSceneWhenTheDiskFills) {
  if (!have_display()) GTEST_SKIP() << "synth needs an X display: run under xvfb-run (scripts/test.sh does)";
  Scratch s;
  FullDisk disk(s);
  std::printf("[ disk ] full disk by %s\n", disk.mechanism());
  ASSERT_EQ(run_prism3d(synth_args(s / "old", 1), s / "old.log").exit_code, 0);
  ASSERT_EQ(run_prism3d(synth_args(s / "ref", 2), s / "ref.log").exit_code, 0);
  const auto old_files = snapshot_files(s / "old");
  const auto new_files = snapshot_files(s / "ref");  // same seed, same files (synth is deterministic)
  // Level folders share identical files as hard links: what the disk holds is less than the sum.
  const std::uint64_t new_bytes = disk_bytes(s / "ref");
  for (std::uint64_t free : {std::uint64_t(0), new_bytes / 3}) {
    SCOPED_TRACE("free " + std::to_string(free) + " bytes");
    const ChildResult r = disk.run(s / "old", free, synth_args(disk.out(), 2), s / "after", s / "run.log");
    const std::string file =
        expect_clean_failure(r, disk.out().string(), disk.reason(), old_files, snapshot_files(s / "after"),
                             [&](const std::string& name, const std::string& bytes) {
                               const auto it = new_files.find(name);
                               return it != new_files.end() && it->second == bytes;
                             });
    std::printf("[ disk ] %llu KiB free: synth stopped at %s\n", static_cast<unsigned long long>(free / 1024),
                file.c_str());
  }
}

TEST(ReadOnlyOutput, SynthFailsCleanlyAndKeepsThePreviousScene) {
  if (!have_display()) GTEST_SKIP() << "synth needs an X display: run under xvfb-run (scripts/test.sh does)";
  Scratch s;
  ReadOnly ro(s);
  std::printf("[ read-only ] %s\n", ro.mechanism());
  ASSERT_EQ(run_prism3d(synth_args(s / "old", 1), s / "old.log").exit_code, 0);
  const auto before = snapshot_files(s / "old");
  ro.make_read_only(s / "old");
  const auto r = ro.run(synth_args(s / "old", 2), s / "run.log");
  expect_clean_failure(r, (s / "old").string(), "Permission denied", before, snapshot_files(s / "old"),
                       [](const std::string&, const std::string&) { return false; });
}

}  // namespace
}  // namespace prism3d::reliability
