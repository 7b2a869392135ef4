#pragma once
// edi.json (per image: c, energy, events; PSNR/SSIM of EDI and blurry images when gt/sharp
// exists) for `prism3d edi` and the EDI scene copies of `--events`.
#include <filesystem>

#include "core/events/edi.hpp"

#include <string>

namespace prism3d::app {

struct EdiReport {
  double mean_c = 0, median_c = 0;  // over the finite per-image thresholds (0 when none)
  int n_c = 0;
  int n_gt = 0;                     // images compared with gt/sharp
  double mean_psnr = 0, mean_ssim = 0, mean_input_psnr = 0, mean_input_ssim = 0;
};

EdiReport write_edi_report(const std::filesystem::path& scene, const std::filesystem::path& out_dir,
                           const events::EdiResult& result, const events::EdiOptions& options,
                           const std::filesystem::path& json_path);

// A threshold option's value: a finite number > 0, else a UsageError naming --option and what it
// accepts (`words`, e.g. "'auto', 'scene' or ", precedes "a positive number").
double parse_positive_option(const std::string& value, const std::string& option, const std::string& words);

}  // namespace prism3d::app
