#pragma once
// The run folder of `prism3d train` (docs/formats.md#run-folder): config.json, checkpoint.p3d, log.csv at
// checkpoints; point_cloud.ply, sparse/, trajectories.tum, deblurred/, novel/, metrics.json at
// the end; eval.csv every --eval-every iterations. Every file is written atomically.
#include <filesystem>

#include "core/io/json.hpp"
#include "core/train/evaluation.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::train {

class RunOutputs {
 public:
  RunOutputs(std::filesystem::path dir, const TrainingSession& session);
  void after_iteration(TrainingSession& session);
  void finish(TrainingSession& session);
  void write_checkpoint(const TrainingSession& session);

 private:
  void write_log(const TrainingSession& session);
  void write_trajectories(const TrainingSession& session);
  void write_progress_eval(TrainingSession& session);
  std::filesystem::path dir_;
  std::string eval_csv_;  // eval.csv so far (--eval-every)
};

io::Json metrics_to_json(const Metrics& m, const TrainingSession& s, double peak_rss_mib);
double peak_rss_mib();

}  // namespace prism3d::train
