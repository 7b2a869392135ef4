#include "core/train/checkpoint.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/common/crc32.hpp"
#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"

namespace prism3d::train {
namespace {

constexpr char kMagic[8] = {'P', '3', 'D', 'C', 'K', 'P', 'T', '\n'};
enum class Kind : std::uint8_t { kF32 = 1, kF64 = 2, kI64 = 3, kBytes = 4 };

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void put_entry(std::string& out, const std::string& name, Kind kind, const void* data, std::uint64_t bytes) {
  put(out, static_cast<std::uint32_t>(name.size()));
  out += name;
  put(out, static_cast<std::uint8_t>(kind));
  put(out, bytes);
  put(out, crc32(data, bytes));
  out.append(static_cast<const char*>(data), bytes);
}

class Cursor {
 public:
  Cursor(const std::string& buf, const std::filesystem::path& path) : buf_(buf), path_(path) {}
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  const char* take(std::uint64_t n, const char* what) {
    need(n, what);
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
  }
  bool done() const { return pos_ == buf_.size(); }
  [[noreturn]] void fail(const std::string& msg) const {
    throw Error(path_.string() + ": byte " + std::to_string(pos_) + ": " + msg);
  }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > buf_.size() - pos_)
      fail(std::string("file ends inside ") + what + " (need " + std::to_string(n) + " bytes, " +
           std::to_string(buf_.size() - pos_) + " left): truncated checkpoint");
  }
  const std::string& buf_;
  const std::filesystem::path& path_;
  std::size_t pos_ = 0;
};

template <typename T>
std::vector<T> decode(const char* p, std::uint64_t bytes, Cursor& c, const std::string& name) {
  if (bytes % sizeof(T) != 0) c.fail("entry '" + name + "' has a size that is not a whole number of elements");
  std::vector<T> v(bytes / sizeof(T));
  if (bytes) std::memcpy(v.data(), p, bytes);
  if constexpr (std::is_floating_point_v<T>) {
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        c.fail("entry '" + name + "' element " + std::to_string(i) + " is not finite (NaN/Inf)");
  }
  return v;
}

template <typename M>
const typename M::mapped_type& lookup(const M& m, const std::string& key) {
  auto it = m.find(key);
  if (it == m.end()) throw Error("checkpoint has no entry '" + key + "'");
  return it->second;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size) { return prism3d::crc32(data, size); }

const std::vector<float>& CheckpointArchive::get_f32(const std::string& k) const { return lookup(f32, k); }
const std::vector<double>& CheckpointArchive::get_f64(const std::string& k) const { return lookup(f64, k); }
const std::vector<std::int64_t>& CheckpointArchive::get_i64(const std::string& k) const { return lookup(i64, k); }
const std::string& CheckpointArchive::get_bytes(const std::string& k) const { return lookup(bytes, k); }

void write_checkpoint(const std::filesystem::path& path, const CheckpointArchive& a) {
  std::string out(kMagic, sizeof kMagic);
  put(out, kCheckpointVersion);
  put(out, static_cast<std::uint64_t>(a.f32.size() + a.f64.size() + a.i64.size() + a.bytes.size()));
  for (const auto& [k, v] : a.f32) put_entry(out, k, Kind::kF32, v.data(), v.size() * sizeof(float));
  for (const auto& [k, v] : a.f64) put_entry(out, k, Kind::kF64, v.data(), v.size() * sizeof(double));
  for (const auto& [k, v] : a.i64) put_entry(out, k, Kind::kI64, v.data(), v.size() * sizeof(std::int64_t));
  for (const auto& [k, v] : a.bytes) put_entry(out, k, Kind::kBytes, v.data(), v.size());
  put(out, crc32(out.data(), out.size()));  // whole-file CRC catches torn or spliced files
  io::write_file_atomic(path, out);
}

CheckpointArchive read_checkpoint(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path.string() + ": cannot open checkpoint");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string buf = ss.str();
  Cursor c(buf, path);
  const char* magic = c.take(sizeof kMagic, "the magic number");
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) c.fail("not a PRISM3D checkpoint (bad magic)");
  auto version = c.get<std::uint32_t>("the version");
  if (version != kCheckpointVersion)
    c.fail("checkpoint version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kCheckpointVersion));
  if (buf.size() < sizeof kMagic + 4 + 8 + 4) c.fail("truncated checkpoint");
  std::uint32_t file_crc;
  std::memcpy(&file_crc, buf.data() + buf.size() - 4, 4);
  if (crc32(buf.data(), buf.size() - 4) != file_crc) c.fail("file CRC mismatch: torn or corrupt checkpoint");
  auto count = c.get<std::uint64_t>("the entry count");
  CheckpointArchive a;
  for (std::uint64_t e = 0; e < count; ++e) {
    auto name_len = c.get<std::uint32_t>("an entry name length");
    if (name_len > 4096) c.fail("entry name length " + std::to_string(name_len) + " is implausible");
    std::string name(c.take(name_len, "an entry name"), name_len);
    auto kind = static_cast<Kind>(c.get<std::uint8_t>("an entry kind"));
    auto bytes = c.get<std::uint64_t>("an entry size");
    auto crc = c.get<std::uint32_t>("an entry CRC");
    const char* data = c.take(bytes, ("entry '" + name + "'").c_str());
    if (crc32(data, bytes) != crc) c.fail("entry '" + name + "' CRC mismatch");
    switch (kind) {
      case Kind::kF32: a.f32[name] = decode<float>(data, bytes, c, name); break;
      case Kind::kF64: a.f64[name] = decode<double>(data, bytes, c, name); break;
      case Kind::kI64: a.i64[name] = decode<std::int64_t>(data, bytes, c, name); break;
      case Kind::kBytes: a.bytes[name] = std::string(data, bytes); break;
      default: c.fail("entry '" + name + "' has unknown kind " + std::to_string(int(kind)));
    }
  }
  c.get<std::uint32_t>("the file CRC");
  if (!c.done()) c.fail("trailing bytes after the last entry");
  return a;
}

}  // namespace prism3d::train
