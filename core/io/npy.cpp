#include "core/io/npy.hpp"

#include <cstring>
#include <limits>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

// The value of 'key' in the header dict, as raw text up to the next top-level ',' or '}'.
std::string dict_value(const std::string& h, const std::string& key, const std::string& file) {
  size_t k = h.find("'" + key + "'");
  if (k == std::string::npos) k = h.find("\"" + key + "\"");
  if (k == std::string::npos) throw Error(file + ": npy header has no '" + key + "' entry");
  size_t colon = h.find(':', k);
  if (colon == std::string::npos) throw Error(file + ": npy header: expected ':' after '" + key + "'");
  size_t i = colon + 1;
  while (i < h.size() && h[i] == ' ') ++i;
  int depth = 0;
  size_t j = i;
  for (; j < h.size(); ++j) {
    const char c = h[j];
    if (c == '(' || c == '[')
      ++depth;
    else if (c == ')' || c == ']')
      --depth;
    else if ((c == ',' || c == '}') && depth == 0)
      break;
  }
  return std::string(trim(std::string_view(h).substr(i, j - i)));
}

}  // namespace

NpyArray read_npy(const fs::path& path) {
  const std::string bytes = read_file_bytes(path);
  const std::string file = path.string();
  ByteReader r(bytes, file);
  r.require(8, "npy magic and version");
  if (bytes.compare(0, 6, "\x93NUMPY") != 0) r.fail("expected the npy magic '\\x93NUMPY'");
  r.read<std::uint32_t>("magic");
  r.read<std::uint16_t>("magic");
  const auto major = r.read<std::uint8_t>("major version");
  r.read<std::uint8_t>("minor version");
  size_t header_len = 0;
  if (major == 1)
    header_len = r.read<std::uint16_t>("header length");
  else if (major == 2 || major == 3)
    header_len = r.read<std::uint32_t>("header length");
  else
    r.fail_at(6, "unsupported npy version " + std::to_string(major) + " (expected 1, 2 or 3)");
  r.require(header_len, "npy header");
  const size_t data_at = r.offset() + header_len;
  const std::string header = bytes.substr(r.offset(), header_len);

  NpyArray a;
  std::string descr = dict_value(header, "descr", file);
  if (descr.size() < 2 || (descr.front() != '\'' && descr.front() != '"'))
    throw Error(file + ": npy header: expected a quoted 'descr'");
  descr = descr.substr(1, descr.size() - 2);
  a.dtype = descr;
  if (dict_value(header, "fortran_order", file) != "False")
    throw Error(file + ": npy array is in Fortran order (expected C order)");
  const std::string shape = dict_value(header, "shape", file);
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')')
    throw Error(file + ": npy header: expected a tuple 'shape', got '" + shape + "'");
  size_t count = 1;
  // A plain loop rather than std::views::split: clang 14 cannot compile libstdc++ 12's ranges
  // (the fuzz build, tests/fuzz, uses clang).
  const std::string_view dims = std::string_view(shape).substr(1, shape.size() - 2);
  for (size_t b = 0; b <= dims.size();) {
    size_t e = dims.find(',', b);
    if (e == std::string_view::npos) e = dims.size();
    std::string_view t = trim(dims.substr(b, e - b));
    b = e + 1;
    if (t.empty()) continue;
    std::size_t d = 0;
    if (!parse_number(t, d)) throw Error(file + ": npy header: bad shape '" + shape + "'");
    a.shape.push_back(d);
    if (d != 0 && count > std::numeric_limits<size_t>::max() / d)
      throw Error(file + ": npy shape '" + shape + "' overflows");
    count *= d;
  }

  if (descr.size() < 3) throw Error(file + ": npy dtype '" + descr + "' not supported");
  const char order = descr[0], kind = descr[1];
  std::size_t size = 0;
  if (!parse_number(std::string_view(descr).substr(2), size))
    throw Error(file + ": npy dtype '" + descr + "' not supported");
  if (order == '>' && size > 1)
    throw Error(file + ": npy dtype '" + descr + "' is big-endian (expected little-endian)");
  const bool ok = (kind == 'f' && (size == 4 || size == 8)) ||
                  ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8));
  if (!ok) throw Error(file + ": npy dtype '" + descr + "' not supported (expected float32/64 or integers)");
  ByteReader d(std::string_view(bytes).substr(data_at), file);
  if (count > d.remaining() / size)
    throw Error(file + ": byte offset " + std::to_string(data_at) + ": shape " + shape + " needs " +
                std::to_string(count) + " x " + std::to_string(size) + " bytes, the file has " +
                std::to_string(d.remaining()));
  a.data.resize(count);
  const char* p = bytes.data() + data_at;
  for (size_t i = 0; i < count; ++i, p += size) {
    double v = 0;
    if (kind == 'f') {
      if (size == 4) {
        float f;
        std::memcpy(&f, p, 4);
        v = f;
      } else
        std::memcpy(&v, p, 8);
    } else if (kind == 'i') {
      if (size == 1) {
        std::int8_t x;
        std::memcpy(&x, p, 1);
        v = x;
      }
      if (size == 2) {
        std::int16_t x;
        std::memcpy(&x, p, 2);
        v = x;
      }
      if (size == 4) {
        std::int32_t x;
        std::memcpy(&x, p, 4);
        v = x;
      }
      if (size == 8) {
        std::int64_t x;
        std::memcpy(&x, p, 8);
        v = double(x);
      }
    } else {
      if (size == 1) {
        std::uint8_t x;
        std::memcpy(&x, p, 1);
        v = x;
      }
      if (size == 2) {
        std::uint16_t x;
        std::memcpy(&x, p, 2);
        v = x;
      }
      if (size == 4) {
        std::uint32_t x;
        std::memcpy(&x, p, 4);
        v = x;
      }
      if (size == 8) {
        std::uint64_t x;
        std::memcpy(&x, p, 8);
        v = double(x);
      }
    }
    a.data[i] = v;
  }
  return a;
}

void write_npy(const fs::path& path, const std::vector<std::size_t>& shape, const std::vector<double>& data) {
  size_t count = 1;
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    count *= shape[i];
    s += std::to_string(shape[i]);
    if (shape.size() == 1 || i + 1 < shape.size()) s += ",";
    if (i + 1 < shape.size()) s += " ";
  }
  s += ")";
  if (count != data.size()) throw Error(path.string() + ": cannot write npy: shape does not match the data size");
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': " + s + ", }";
  // Pad so that the data starts on a 64-byte boundary, header ends with '\n'.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += char(1);
  out += char(0);
  const std::uint16_t len = static_cast<std::uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  out += header;
  out.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(double));
  write_file_atomic(path, out);
}

}  // namespace prism3d::io
