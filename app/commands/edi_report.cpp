#include "app/commands/edi_report.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "app/args.hpp"

namespace prism3d::app {

double parse_positive_option(const std::string& value, const std::string& option, const std::string& words) {
  try {
    size_t used = 0;
    const double c = std::stod(value, &used);
    if (used != value.size() || !(c > 0) || !std::isfinite(c)) throw std::invalid_argument("bad");
    return c;
  } catch (const std::exception&) {
    throw UsageError("option --" + option + " expects " + words + "a positive number, got '" + value + "'");
  }
}

}  // namespace prism3d::app
