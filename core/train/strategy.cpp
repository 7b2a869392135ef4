#include "core/train/strategy.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace prism3d::train {

Strategy::~Strategy() = default;

}  // namespace prism3d::train
