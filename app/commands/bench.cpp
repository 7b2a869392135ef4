// `prism3d bench <what>`: benchmarks printing one JSON line per configuration. Each benchmark
// is one entry of kBenches (add "train", "init", ... there).
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands/commands.hpp"
#include "app/commands/init_options.hpp"
#include "core/common/error.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::app {
namespace {

using render::Camera;
using render::Gaussians;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int parse_count(const std::string& s) {
  // "4k", "100k", "1m" or a plain number.
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  std::string suf(end);
  if (suf == "k" || suf == "K")
    v *= 1e3;
  else if (suf == "m" || suf == "M")
    v *= 1e6;
  else if (!suf.empty() || v <= 0)
    throw UsageError("bad Gaussian count '" + s + "'");
  return int(v);
}

// A room-like box in front of the camera (floor, ceiling, side and back walls), points sampled
// uniformly on it as an SfM cloud would be, splat sizes 0.1-1 x the point spacing as after the
// usual nearest-neighbour init, opacity about 0.5, a texture in the DC colour and random SH.
Gaussians room_scene(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  struct Wall {
    int axis;  // fixed coordinate
    float value;
    float lo[3], hi[3];
  };
  const float x0 = -1.6f, x1 = 1.6f, y0 = -1.1f, y1 = 1.1f, z0 = 0.3f, z1 = 4.0f;
  const Wall walls[] = {{1, y1, {x0, 0, z0}, {x1, 0, z1}},
                        {1, y0, {x0, 0, z0}, {x1, 0, z1}},
                        {0, x0, {0, y0, z0}, {0, y1, z1}},
                        {0, x1, {0, y0, z0}, {0, y1, z1}},
                        {2, z1, {x0, y0, 0}, {x1, y1, 0}}};
  std::vector<float> area;
  float total = 0;
  for (const Wall& w : walls) {
    float a = 1;
    for (int k = 0; k < 3; ++k)
      if (k != w.axis) a *= w.hi[k] - w.lo[k];
    area.push_back(a);
    total += a;
  }
  const float spacing = std::sqrt(total / float(n));
  std::discrete_distribution<int> pick(area.begin(), area.end());
  Gaussians g;
  g.resize(n);
  for (int i = 0; i < n; ++i) {
    const Wall& w = walls[pick(rng)];
    float p[3];
    for (int k = 0; k < 3; ++k) p[k] = k == w.axis ? w.value : w.lo[k] + u(rng) * (w.hi[k] - w.lo[k]);
    for (int k = 0; k < 3; ++k) g.means[3 * i + k] = p[k] + 0.02f * spacing * (u(rng) - 0.5f);
    const float s = (0.1f + 0.9f * u(rng)) * spacing;
    for (int k = 0; k < 3; ++k) g.log_scales[3 * i + k] = std::log(s * (0.7f + 0.6f * u(rng)));
    for (int k = 0; k < 4; ++k) g.quats[4 * i + k] = u(rng) - 0.5f;
    g.quats[4 * i] += 0.5f;
    g.opacity_logits[i] = 1.0f * (u(rng) - 0.5f);  // sigmoid: 0.38..0.62
    const float checker = (int(std::floor(p[0] * 3) + std::floor(p[1] * 3) + std::floor(p[2] * 3)) & 1) ? 0.8f : 0.2f;
    for (int k = 0; k < 3; ++k) g.sh0[3 * i + k] = (checker * (0.6f + 0.4f * u(rng)) - 0.5f) / 0.28209479f;
    for (int k = 0; k < render::kShRestCoeffs * 3; ++k)
      g.sh_rest[render::kShRestCoeffs * 3 * i + k] = 0.1f * (u(rng) - 0.5f);
  }
  return g;
}

Camera bench_camera(int w, int h) {
  Camera c;
  c.width = w, c.height = h;
  c.fx = c.fy = 0.8 * w;
  c.cx = 0.5 * w, c.cy = 0.5 * h;
  return c;  // at the origin looking down +z into the room
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// On a shared machine the minimum is the steadier figure for comparing two builds.
double minimum(const std::vector<double>& v) { return v.empty() ? 0 : *std::min_element(v.begin(), v.end()); }

double cpu_ms_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Wall time; on a shared machine the process CPU time (all threads) is the steadier figure.
template <class F>
double cpu_time_ms(F&& fn) {
  const double t0 = cpu_ms_now();
  fn();
  return cpu_ms_now() - t0;
}

template <class F>
double time_ms(F&& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int bench_raster(Args& a) {
  const auto sizes = split_list(a.get_or("sizes", "256x192,512x384,1024x768"));
  const auto counts = split_list(a.get_or("counts", "4k,100k,300k"));
  const auto threads_list = split_list(a.get_or("threads", "2"));
  const int runs = a.get_int("runs", 20);
  const int batch_views = a.get_int("batch-views", 15);
  const int degree = a.get_int("sh-degree", 3);
  render::RasterizerOptions raster;
  raster.cpu_isa = a.get_choice("isa", render::CpuIsa::kAuto);
  const render::Backend backend = render::resolve_backend(a.get_choice("backend", render::Backend::kCpu));
  a.finish();
  if (runs < 1) throw UsageError("--runs must be >= 1");
  for (const std::string& cnt : counts) {
    const int n = parse_count(cnt);
    const Gaussians g = room_scene(n, 12345);
    for (const std::string& sz : sizes) {
      int w = 0, h = 0;
      if (std::sscanf(sz.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
        throw UsageError("bad size '" + sz + "' (expected WxH)");
      const Camera cam = bench_camera(w, h);
      for (const std::string& th : threads_list) {
        const int threads = std::stoi(th);
        raster.threads = threads;
        const auto rasterizer = render::make_rasterizer(backend, raster);
        render::Rasterizer& rast = *rasterizer;
        render::RenderOptions opt;
        opt.sh_degree = degree;
        opt.background = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
        std::mt19937 rng(7);
        std::normal_distribution<float> nd(0.f, 1.f);
        std::vector<float> d_color(std::size_t(w) * h * 3), d_alpha(std::size_t(w) * h);
        for (auto& v : d_color) v = 1e-3f * nd(rng);
        for (auto& v : d_alpha) v = 1e-3f * nd(rng);
        render::GaussianGrads grads;
        grads.resize(g.size());
        grads.set_zero();
        std::vector<double> fwd, fwd_bwd, bwd_only, cpu_fwd_bwd;
        for (int r = 0; r < runs + 2; ++r) {
          render::Render out;
          double tf = 0, tb = 0;
          const double tc = cpu_time_ms([&] {
            tf = time_ms([&] { out = rast.forward(g, cam, opt); });
            tb = time_ms([&] { rast.backward(g, cam, opt, out, {d_color.data(), d_alpha.data(), nullptr}, grads); });
          });
          if (r < 2) continue;  // warm-up
          fwd.push_back(tf), bwd_only.push_back(tb), fwd_bwd.push_back(tf + tb);
          cpu_fwd_bwd.push_back(tc);
        }
        std::vector<Camera> cams;
        for (int k = 0; k < batch_views; ++k) {
          Camera c = cam;
          c.t = Eigen::Vector3d(0.002 * k, -0.001 * k, 0.003 * k);
          cams.push_back(c);
        }
        std::vector<double> batch;
        const int batch_runs = std::max(3, runs / 5);
        for (int r = 0; batch_views > 0 && r < batch_runs + 1; ++r) {
          const double tb = time_ms([&] { (void)rast.forward_batch(g, cams, opt); });
          if (r > 0) batch.push_back(tb / batch_views);
        }
        rusage ru{};
        getrusage(RUSAGE_SELF, &ru);
        std::printf(
            "{\"bench\":\"raster\",\"backend\":\"%s\",\"width\":%d,\"height\":%d,\"gaussians\":%d,\"threads\":%d,"
            "\"isa\":\"%s\",\"sh_degree\":%d,\"runs\":%d,\"forward_ms\":%.2f,\"backward_ms\":%.2f,"
            "\"forward_backward_ms\":%.2f,\"forward_backward_cpu_ms\":%.2f,"
            "\"forward_min_ms\":%.2f,\"forward_backward_min_ms\":%.2f,\"forward_backward_cpu_min_ms\":%.2f,"
            "\"batch_views\":%d,\"batch_ms_per_view\":%.2f,"
            "\"peak_rss_mb\":%.1f}\n",
            render::to_string(backend), w, h, n, threads, rast.kernels().c_str(), degree, runs, median(fwd),
            median(bwd_only), median(fwd_bwd), median(cpu_fwd_bwd), minimum(fwd), minimum(fwd_bwd),
            minimum(cpu_fwd_bwd), batch_views, median(batch), ru.ru_maxrss / 1024.0);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace

// In bench_train.cpp.
int bench_train(Args& a);
// In bench_init.cpp.
int bench_init(Args& a);
// In bench_tracks.cpp.
int bench_tracks(Args& a);
// In bench_edi.cpp.
int bench_edi(Args& a);

namespace {

const std::map<std::string, std::function<int(Args&)>>& benches() {
  static const std::map<std::string, std::function<int(Args&)>> kBenches = {
      {"raster", bench_raster}, {"train", bench_train}, {"init", bench_init},
      {"tracks", bench_tracks}, {"edi", bench_edi},
  };
  return kBenches;
}

}  // namespace

int bench_command(Args& a) {
  const std::string what = a.positional(0, "benchmark name");
  auto it = benches().find(what);
  if (it == benches().end()) throw UsageError("unknown benchmark '" + what + "'");
  return it->second(a);
}

std::string bench_usage() {
  return "usage: prism3d bench raster [--sizes 256x192,512x384,1024x768]\n"
         "                            [--counts 4k,100k,300k] [--threads 2[,1]]\n"
         "                            [--runs 20] [--batch-views 15] [--sh-degree 3]\n"
         "                            [--isa auto|avx2|avx512] [--backend cpu|vulkan|auto]\n"
         "  Renders a fixed seeded room-like scene; prints median forward,\n"
         "  forward+backward (wall and process CPU time) and forward_batch (per view)\n"
         "  times and peak RSS. On a shared machine set OMP_WAIT_POLICY=passive.\n"
         "usage: prism3d bench train SCENE [--views 15,5,1] [--downsample 2[,1]] [--iters 20]\n"
         "                            [--warmup 3] [--init gt-oracle] [--threads N] [--backend cpu|vulkan|auto]\n"
         "                            [--gaussians RUN/point_cloud.ply [--counts 5k,50k,200k]\n"
         "                             [--at-iteration 3000]] [--backward-views 0[,5]]\n"
         "  Per configuration: median seconds per training iteration, the mean time of each\n"
         "  stage, and the same n forward+backward rasterizations alone (ratio = iteration /\n"
         "  raster). --gaussians starts from a trained model resampled to each count.\n"
         "  --backward-views: each n also with train --backward-views K (K < n).\n"
         "usage: prism3d bench init SCENE_L1 SCENE_L3 ... [--methods builtin,colmap] [init options]\n"
         "                            [--gt-blur-paths | --blur-paths REL] [--model REL] [--out DIR]\n"
         "                            [--pass-ape 2] [--pass-rot 2] [--verbose]\n"
         "  Registered/total, Sim(3) camera-centre RMSE / GT scene radius (%), max and mean\n"
         "  rotation error, pass/fail, points, mean track length, reprojection error, seconds;\n"
         "  needs SCENE/gt/sparse. The headline and pass/fail are against each exposure's mean\n"
         "  pose (SCENE/gt/subframes.txt), the pose a blurry image shows; the mid-exposure GT\n"
         "  (gt/sparse) is scored beside it, with the floor (the exposure means against it).\n"
         "  Without sub-frames the mid-exposure GT is the headline. Pass: every view registered,\n"
         "  APE <= --pass-ape % and max rotation error <= --pass-rot degrees.\n"
         "  --gt-blur-paths (diagnostic): builtin's flow between pairs blurred along each\n"
         "  other's true blur path (from gt/subframes.txt and the GT points); --blur-paths REL:\n"
         "  the same with the paths in SCENE/REL (lines NAME dx1 dy1 dx2 dy2 ..., full-res px).\n"
         "usage: prism3d bench tracks SCENE... [--gt mean|mid] [--tracks half,full] [init options]\n"
         "  The builtin SfM's tracks (--tracks, a list of: half, full: DIS flow to half or full\n"
         "  resolution; sift; half+sift; full+sift; model:DIR, the tracks of a COLMAP model of the\n"
         "  same images, e.g. COLMAP's own) against the GT poses\n"
         "  (each exposure's mean pose from gt/subframes.txt, or --gt mid the mid-exposure one): residuals of\n"
         "  the tracks triangulated there, and the APE of the builtin's refinement stage\n"
         "  started at the GT poses (what the tracks alone make of the right answer).\n"
         "usage: prism3d bench edi --out DIR [--c 0.1,0.2,0.3,0.5] [--presets room,forward,object]\n"
         "                         [--levels 7,9,11] [--noise off,on] [--views 10] [--size 120x90]\n"
         "                         [--seed 1] [--energy KIND] [--sweep C,C,...] [--markdown]\n"
         "                         [--c-min 0.05] [--c-max 1] [--near 0.1667] [--smooth 0]\n"
         "                         [--log-eps 0] [--log-energy] [--far-min-events 1] [--zero-phase]\n"
         "                         [--curves] [--warp-smooth 2] [--warp-tile 16]\n"
         "  The contrast-threshold estimate against known sensors: per true c, preset and noise\n"
         "  a scene is synthesised into DIR (reused when there) and each level deblurred by EDI\n"
         "  with the estimate and with the true c: median estimate and quartiles over the images,\n"
         "  mean EDI PSNR at both, blurry PSNR (--sweep: also at each fixed c). --noise on:\n"
         "  mismatch 0.03, per-event noise 0.03, refractory 100 us, 1 Hz background activity,\n"
         "  0.1 Hz leak, 0.1 % hot pixels at 20 Hz. --c-min/--c-max: the search range, --near: the\n"
         "  far energy's window (fraction of T), --smooth: its latent blur (px), --far-min-events: its\n"
         "  fewest events per pixel, --warp-smooth/--warp-tile: the warp energy's log-latent blur (px)\n"
         "  and tile side (px), --log-eps: EDI's\n"
         "  log offset, --log-energy: energies on log L, --zero-phase: sensor reference at the\n"
         "  frame at each burst, --curves: per-image energy/PSNR at the --sweep values (stderr).\n"
         "  Needs an X display (synth).\n"
         "init options (bench init, bench tracks; defaults in parentheses):\n" +
         init_options_help();
}

}  // namespace prism3d::app
