// libFuzzer target: JSON parser, round trip through the writer, and the training config reader.
#include <cstdlib>

#include "core/common/error.hpp"
#include "core/io/json.hpp"
#include "core/train/train_config.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  io::Json j;
  try {
    j = io::parse_json(fuzz::as_view(data, size), "fuzz.json");
  } catch (const Error&) {
    return 0;
  }
  // What the writer emits must parse back to the same value (non-finite numbers cannot occur:
  // the parser only yields finite ones).
  const std::string text = io::dump_json(j, 1);
  if (!(io::parse_json(text, "roundtrip") == j)) std::abort();
  try {
    train::config_from_json(j);
  } catch (const Error&) {
  }
  return 0;
}
