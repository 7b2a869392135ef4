// libFuzzer target: checkpoint.p3d reader. Each input is read as is, then again with its
// whole-file CRC recomputed, so that mutations get past the CRC into the entry parser.
#include <cstring>

#include "core/common/error.hpp"
#include "core/train/checkpoint.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  std::string bytes(fuzz::as_view(data, size));
  try {
    train::read_checkpoint(fuzz::write_scratch("raw.p3d", bytes));
  } catch (const Error&) {
  }
  if (bytes.size() >= 4) {
    const std::uint32_t crc = train::crc32(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
    try {
      train::read_checkpoint(fuzz::write_scratch("fixed.p3d", bytes));
    } catch (const Error&) {
    }
  }
  return 0;
}
