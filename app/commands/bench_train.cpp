// `prism3d bench train SCENE`: where the time of a training iteration goes, stage by stage, at
// several image sizes, virtual-view counts and Gaussian counts, next to the time of the same
// n forward + backward rasterizations alone. One JSON line per configuration, then a table.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "app/args.hpp"
#include "core/common/error.hpp"
#include "core/io/ply.hpp"
#include "core/render/cpu/cpu_frame.hpp"
#include "core/train/checkpoint.hpp"
#include "core/train/blur_model.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::app {
namespace {

using Clock = std::chrono::steady_clock;

// `count` Gaussians that look like `src` (a trained model): a uniform subset when fewer, else
// every row plus copies of rows drawn by opacity, each copy moved by one of its own scales.
render::Gaussians resample(const render::Gaussians& src, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> rows;
  const std::size_t n = src.size();
  if (count <= n) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    std::shuffle(all.begin(), all.end(), rng);
    rows.assign(all.begin(), all.begin() + count);
    std::sort(rows.begin(), rows.end());
  } else {
    for (std::size_t i = 0; i < n; ++i) rows.push_back(i);
    std::vector<double> w(n);
    for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / (1.0 + std::exp(-double(src.opacity_logits[i])));
    std::discrete_distribution<std::size_t> pick(w.begin(), w.end());
    while (rows.size() < count) rows.push_back(pick(rng));
  }
  render::Gaussians g;
  g.resize(rows.size());
  std::normal_distribution<float> normal;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t i = rows[k];
    for (int c = 0; c < 3; ++c) {
      const float jitter = k >= n && count > n ? normal(rng) * std::exp(src.log_scales[3 * i + c]) : 0.f;
      g.means[3 * k + c] = src.means[3 * i + c] + jitter;
      g.log_scales[3 * k + c] = src.log_scales[3 * i + c];
      g.sh0[3 * k + c] = src.sh0[3 * i + c];
    }
    for (int c = 0; c < 4; ++c) g.quats[4 * k + c] = src.quats[4 * i + c];
    g.opacity_logits[k] = src.opacity_logits[i];
    std::copy_n(src.sh_rest.begin() + std::ptrdiff_t(i) * render::kShRestCoeffs * 3, render::kShRestCoeffs * 3,
                g.sh_rest.begin() + std::ptrdiff_t(k) * render::kShRestCoeffs * 3);
  }
  return g;
}

// A run's point_cloud.ply or the Gaussians of its checkpoint.p3d (a run still in progress).
render::Gaussians load_gaussians(const std::filesystem::path& path) {
  if (path.extension() != ".p3d") return io::read_gaussian_ply(path).gaussians;
  return train::checkpoint_gaussians(train::read_checkpoint(path), path);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// n forward + backward rasterizations of the same Gaussians and cameras as the trainer's,
// without anything else of an iteration: the floor an iteration is compared with.
struct RasterTime {
  double seconds = 0;
  double pairs_per_tile = 0;  // Gaussian-tile pairs of one view / tiles: the compositing load
};

RasterTime raster_seconds(train::TrainingSession& s, int image, int reps) {
  render::RenderOptions opt;
  opt.sh_degree = s.active_sh_degree();
  const auto cams = s.virtual_cameras(image);
  render::GaussianGrads grads;
  grads.resize(s.gaussians().size());
  std::vector<double> t;
  double pairs = 0;
  std::vector<render::Render> views;  // kept between repetitions, as the trainer keeps its own
  std::vector<float> d;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    s.rasterizer().forward_batch_into(s.gaussians(), cams, opt, views);
    d.assign(views.front().color.size(), 1e-6f);
    render::RenderGradIn in;
    in.d_color = d.data();
    for (std::size_t k = 0; k < cams.size(); ++k)
      s.rasterizer().backward(s.gaussians(), cams[k], opt, views[k], in, grads);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (r == 0)
      if (const auto* f = dynamic_cast<const render::cpu::CpuFrame*>(views.front().state.get()))
        pairs = double(f->tile_list.size()) / double(f->tiles_x * f->tiles_y);
  }
  return {median(t), pairs};
}

struct Row {
  int width = 0, height = 0, n = 0, backward_views = 0;
  std::size_t gaussians = 0;
  double iteration = 0, raster = 0, snapshot = 0, checkpoint = 0, pairs_per_tile = 0;
  train::StageTimes mean;
};

}  // namespace

int bench_train(Args& a) {
  const std::string scene = a.positional(1, "SCENE");
  train::TrainConfig base;
  base.scene = scene;
  base.init = a.get_choice("init", train::InitSource::kGtOracle);
  base.threads = a.get_int("threads", 0);
  base.backend = render::resolve_backend(a.get_choice("backend", render::Backend::kCpu));
  const std::vector<int> downsamples = parse_int_list("downsample", a.get_or("downsample", "2"), 1);
  const std::vector<int> views = parse_int_list("views", a.get_or("views", "15,5,1"), 1);
  const std::vector<int> backward_views = parse_int_list("backward-views", a.get_or("backward-views", "0"), 0);
  const auto from = a.get("gaussians");  // a trained model: point_cloud.ply or checkpoint.p3d
  const std::vector<int> counts =
      from ? parse_int_list("counts", a.get_or("counts", "5000,50000,200000"), 1, true) : std::vector<int>{};
  const int iters = a.get_int("iters", 20);
  const int warmup = a.get_int("warmup", 3);
  const int at = a.get_int("at-iteration", 3000);
  a.finish();
  if (iters < 1 || warmup < 0) throw UsageError("--iters must be >= 1 and --warmup >= 0");
  render::Gaussians trained;
  if (from) trained = load_gaussians(*from);
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / "prism3d_bench_train.p3d";
  std::vector<Row> rows;
  for (int ds : downsamples) {
    const auto dataset = train::load_train_dataset(base.scene, base.init, ds);
    const std::vector<int> cs = from ? counts : std::vector<int>{0};
    for (int count : cs) {
      const render::Gaussians g = from ? resample(trained, std::size_t(count), 7) : render::Gaussians{};
      for (int n : views)
        for (int kb : backward_views) {
          if (kb >= n) continue;  // the same as every view
          train::TrainConfig cfg = base;
          cfg.downsample = ds;
          cfg.virtual_views = n;
          cfg.backward_views = kb;
          if (from) cfg.cap_max = count;  // relocation only: the count stays what is measured
          train::TrainingSession s(cfg, dataset);
          if (from) s.reset_gaussians(g, at);
          for (int i = 0; i < warmup; ++i) s.run_iteration();
          Row row;
          row.n = n;
          row.backward_views = kb;
          std::vector<double> total;
          std::vector<double> snap;
          for (int i = 0; i < iters; ++i) {
            const train::IterationStats st = s.run_iteration();
            row.mean += st.times;
            total.push_back(st.times.total);
            const auto t0 = Clock::now();
            auto sn = s.make_snapshot(train::TrainerState::kRunning, true);  // what the trainer publishes
            snap.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          }
          const auto t0 = Clock::now();
          s.save_checkpoint(tmp);
          row.checkpoint = std::chrono::duration<double>(Clock::now() - t0).count();
          std::filesystem::remove(tmp);
          row.snapshot = median(snap);
          row.iteration = median(total);
          const RasterTime rt = raster_seconds(s, 0, std::max(3, iters / 2));
          row.raster = rt.seconds, row.pairs_per_tile = rt.pairs_per_tile;
          row.width = s.dataset().camera.width, row.height = s.dataset().camera.height;
          row.gaussians = s.gaussians().size();
          const double inv = 1.0 / iters;
          const train::StageTimes& m = row.mean;
          rusage ru{};
          getrusage(RUSAGE_SELF, &ru);
          std::printf(
              "{\"bench\":\"train\",\"scene\":\"%s\",\"width\":%d,\"height\":%d,\"gaussians\":%zu,\"virtual_views\":%d,"
              "\"backward_views\":%d,\"iterations\":%d,\"median_s_per_iteration\":%.5f,\"raster_s\":%.5f,\"ratio\":%."
              "3f,\"forward_s\":%.5f,"
              "\"blur_mean_s\":%.5f,\"loss_s\":%.5f,\"regularisers_s\":%.5f,\"event_loss_s\":%.5f,\"backward_s\":%.5f,"
              "\"trajectory_s\":%.5f,\"checks_s\":%.5f,\"adam_s\":%.5f,\"strategy_s\":%.5f,\"snapshot_s\":%.5f,"
              "\"checkpoint_s\":%.5f,\"pairs_per_tile\":%.1f,\"peak_rss_mb\":%.1f}\n",
              scene.c_str(), row.width, row.height, row.gaussians, n, kb, iters, row.iteration, row.raster,
              row.iteration / std::max(1e-12, row.raster), m.forward * inv, m.blur_mean * inv, m.loss * inv,
              m.regularisers * inv, m.event_loss * inv, m.backward * inv, m.trajectory * inv, m.checks * inv,
              m.adam * inv, m.strategy * inv, row.snapshot, row.checkpoint, row.pairs_per_tile, ru.ru_maxrss / 1024.0);
          std::fflush(stdout);
          rows.push_back(row);
        }
    }
  }
  // The table of docs/benchmarks.md: milliseconds per iteration (stage means, iteration median).
  std::fprintf(stderr,
               "\n| size | Gaussians | n | iteration | raster n×(fwd+bwd) | ratio | forward | backward | loss+SSIM "
               "| blur mean | regularisers | Adam | strategy | trajectory | checks | snapshot | checkpoint |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double s = 1e3 / iters;
    const auto& m = r.mean;
    std::fprintf(
        stderr,
        "| %dx%d | %zu | %s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | "
        "%.2f | %.2f | %.0f |\n",
        r.width, r.height, r.gaussians,
        (std::to_string(r.n) + (r.backward_views > 0 ? " (" + std::to_string(r.backward_views) + " back)" : ""))
            .c_str(),
        r.iteration * 1e3, r.raster * 1e3, r.iteration / std::max(1e-12, r.raster), m.forward * s, m.backward * s,
        m.loss * s, m.blur_mean * s, m.regularisers * s, m.adam * s, m.strategy * s, m.trajectory * s, m.checks * s,
        r.snapshot * 1e3, r.checkpoint * 1e3);
  }
  return 0;
}

}  // namespace prism3d::app
