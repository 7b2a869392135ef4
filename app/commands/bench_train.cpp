// `prism3d bench train SCENE`: seconds per training iteration at n = 15 and n = 1 virtual views
// on a real scene folder, and peak RSS. One JSON line per configuration.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "app/args.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::app {

int bench_train(Args& a) {
  const std::string scene = a.positional(1, "SCENE");
  train::TrainConfig base;
  base.scene = scene;
  base.init = a.get_choice("init", train::InitSource::kGtOracle);
  base.downsample = a.get_int("downsample", 1);
  base.threads = a.get_int("threads", 0);
  const int iters = a.get_int("iters", 30);
  const int warmup = a.get_int("warmup", 5);
  std::vector<int> views;
  std::stringstream vs(a.get_or("views", "15,1"));
  for (std::string tok; std::getline(vs, tok, ',');) views.push_back(std::stoi(tok));
  a.finish();
  base.iterations = warmup + iters;
  auto dataset = train::load_train_dataset(base.scene, base.init, base.downsample);
  for (int n : views) {
    train::TrainConfig cfg = base;
    cfg.virtual_views = n;
    train::TrainingSession s(cfg, dataset);
    for (int i = 0; i < warmup; ++i) s.run_iteration();
    std::vector<double> t;
    for (int i = 0; i < iters; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      s.run_iteration();
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf(
        "{\"bench\":\"train\",\"scene\":\"%s\",\"width\":%d,\"height\":%d,\"images\":%zu,\"gaussians\":%zu,"
        "\"virtual_views\":%d,\"iterations\":%d,\"median_s_per_iteration\":%.4f,\"min_s_per_iteration\":%.4f,"
        "\"peak_rss_mb\":%.1f}\n",
        scene.c_str(), s.dataset().camera.width, s.dataset().camera.height, s.dataset().views.size(),
        s.gaussians().size(), n, iters, t[t.size() / 2], t.front(), ru.ru_maxrss / 1024.0);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace prism3d::app
