#pragma once
// edi.json (per image: c, energy, energy_kind, events; the thresholds' median and spread; PSNR/SSIM of EDI and blurry
// images when gt/sharp exists) for `prism3d edi` and the EDI scene copies of PRISM3D-E.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/events/edi.hpp"

namespace prism3d::events {

struct EdiReport {
  double mean_c = 0, median_c = 0;  // over the finite per-image thresholds (0 when none)
  double q25_c = 0, q75_c = 0;      // their quartiles (edi.json mean.c_q25 / c_q75, with c_min, c_max)
  int n_c = 0;
  int n_gt = 0;  // images compared with gt/sharp
  double mean_psnr = 0, mean_ssim = 0, mean_input_psnr = 0, mean_input_ssim = 0;
};

// The contrast thresholds of an edi.json: per image (name, c) and the median, quartiles and
// extremes write_edi_report put there (0 when it had no finite threshold). Throws
// prism3d::Error naming the file when it cannot be read.
struct EdiThresholds {
  std::vector<std::pair<std::string, double>> per_image;
  double median_c = 0, q25_c = 0, q75_c = 0, min_c = 0, max_c = 0;
};
EdiThresholds read_edi_thresholds(const std::filesystem::path& json_path);

EdiReport write_edi_report(const std::filesystem::path& scene, const std::filesystem::path& out_dir,
                           const EdiResult& result, const EdiOptions& options, const std::filesystem::path& json_path);

}  // namespace prism3d::events
