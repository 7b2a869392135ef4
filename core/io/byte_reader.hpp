#pragma once
// Bounds-checked parsing helpers shared by the readers: a little-endian cursor over a file held in
// memory, and a line/token reader for text formats. Every failure is a prism3d::Error naming the
// file and the byte offset or line.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/common/error.hpp"

namespace prism3d::io {

// Reads a whole file; throws Error naming the path when it is missing or unreadable.
std::string read_file_bytes(const std::filesystem::path& path);

// A read-only memory map of a whole file (no copy, no zero-fill: large binary files load at
// page-cache speed). Throws like read_file_bytes.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view view() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  size_t size_ = 0;
  bool mapped_ = false;
  std::string fallback_;
};

class ByteReader {
 public:
  ByteReader(std::string_view data, std::string file) : data_(data), file_(std::move(file)) {}

  size_t offset() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }
  bool at_end() const { return pos_ == data_.size(); }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail_at(size_t offset, const std::string& what) const {
    throw Error(file_ + ": byte offset " + std::to_string(offset) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(pos_, what); }

  void require(size_t n, std::string_view what) const {
    if (remaining() < n)
      fail("truncated file: expected " + std::string(what) + " (" + std::to_string(n) + " bytes), only " +
           std::to_string(remaining()) + " left");
  }

  // Host is little-endian (x86-64 / arm64), as are the formats read here.
  template <class T>
  T read(std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    require(sizeof(T), what);
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double read_finite_double(std::string_view what) {
    const size_t at = pos_;
    const double v = read<double>(what);
    if (!std::isfinite(v)) fail_at(at, "expected a finite " + std::string(what) + ", got " + std::to_string(v));
    return v;
  }
  std::string read_cstring(std::string_view what) {
    const void* end = std::memchr(data_.data() + pos_, '\0', remaining());
    if (!end) fail("truncated file: expected NUL-terminated " + std::string(what));
    const size_t n = static_cast<const char*>(end) - (data_.data() + pos_);
    std::string s(data_.data() + pos_, n);
    pos_ += n + 1;
    return s;
  }
  // A count read from the file must fit in what is left, at min_bytes_each per item: checked
  // before anything is allocated for it.
  void check_count(std::uint64_t count, size_t min_bytes_each, size_t count_offset, std::string_view what) const {
    if (min_bytes_each > 0 && count > remaining() / min_bytes_each)
      fail_at(count_offset, "count of " + std::string(what) + " = " + std::to_string(count) + " needs at least " +
                                std::to_string(min_bytes_each) + " bytes each, but only " +
                                std::to_string(remaining()) + " bytes are left");
  }

 private:
  std::string_view data_;
  std::string file_;
  size_t pos_ = 0;
};

// Splits text into lines and whitespace-separated tokens, with line numbers for messages.
class TextReader {
 public:
  TextReader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  // Next physical line (without '\n' / '\r'); false at the end.
  bool next_line(std::string_view& line);
  // Next line that is neither empty nor a '#' comment (after trimming).
  bool next_data_line(std::string_view& line);
  size_t line_number() const { return line_no_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file_ + ":" + std::to_string(line_no_) + ": " + what);
  }

 private:
  std::string_view text_;
  std::string file_;
  size_t pos_ = 0;
  size_t line_no_ = 0;
};

std::string_view trim(std::string_view s);
std::vector<std::string_view> split_ws(std::string_view s);

// Number parsing for text formats: the whole token must be a number; doubles must be finite.
template <class T>
bool parse_number(std::string_view tok, T& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const char* b = tok.data();
  const char* e = b + tok.size();
  auto r = std::from_chars(b, e, out);
  if (r.ec != std::errc() || r.ptr != e) return false;
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(out);
  return true;
}

template <class T>
T parse_token(const TextReader& r, std::string_view tok, std::string_view what) {
  T v{};
  if (!parse_number(tok, v)) {
    std::string kind = std::is_floating_point_v<T> ? "a finite number" : "an integer";
    if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) kind = "a non-negative integer";
    r.fail("expected " + std::string(what) + " as " + kind + ", got '" + std::string(tok) + "'");
  }
  return v;
}

// Shortest decimal text that reads back to exactly the same double.
std::string format_double(double v);

}  // namespace prism3d::io
