#pragma once
// The EDI options shared by `prism3d edi` and the EDI scene copies of `--events`: edi.json
// (core/events/edi_report.hpp) and the threshold option's parser.
#include <string>

#include "core/events/edi_report.hpp"

namespace prism3d::app {

using events::EdiReport;
using events::write_edi_report;

// A threshold option's value: a finite number > 0, else a UsageError naming --option and what it
// accepts (`words`, e.g. "'auto', 'scene' or ", precedes "a positive number").
double parse_positive_option(const std::string& value, const std::string& option, const std::string& words);

}  // namespace prism3d::app
