#include "app/commands/train_options.hpp"

namespace prism3d::app {

train::TrainConfig parse_train_options(Args& a, train::TrainConfig c, std::initializer_list<std::string_view> skip) {
  read_options(a, train::train_options(), c, skip);
  if (!c.resume.empty() && c.out.empty()) c.out = c.resume;
  if (c.events && (c.init == train::InitSource::kImport || c.init == train::InitSource::kGtOracle))
    throw UsageError("--events initializes from the EDI images: use --init builtin or colmap");
  return c;
}

std::string train_options_help(const train::TrainConfig& defaults) {
  return options_help(train::train_options(), defaults) + "  --quiet, --verbose";
}

}  // namespace prism3d::app
