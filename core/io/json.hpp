#pragma once
// A small, strict JSON value with parser and writer (RFC 8259), for config.json, metrics.json and
// scene.json. Objects keep their key order; numbers are doubles (integers up to 2^53 exactly).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace prism3d::io {

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBool), bool_(b) {}
  template <class T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T v) : type_(Type::kNumber), num_(static_cast<double>(v)) {}
  Json(const char* s) : type_(Type::kString), str_(s) {}
  Json(std::string s) : type_(Type::kString), str_(std::move(s)) {}
  Json(std::string_view s) : type_(Type::kString), str_(s) {}
  Json(Array a) : type_(Type::kArray), arr_(std::move(a)) {}
  Json(Object o) : type_(Type::kObject), obj_(std::move(o)) {}
  static Json array() { return Json(Array{}); }
  static Json object() { return Json(Object{}); }

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_bool() const { return type_ == Type::kBool; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  // Typed access; throws prism3d::Error on a type mismatch.
  bool as_bool() const;
  double as_number() const;
  std::int64_t as_int() const;  // the number must be integral
  const std::string& as_string() const;
  const Array& as_array() const;
  Array& as_array();
  const Object& as_object() const;
  Object& as_object();

  // Objects: find returns nullptr when absent; operator[] inserts (turning null into an object).
  const Json* find(std::string_view key) const;
  Json& operator[](std::string_view key);
  const Json& at(std::string_view key) const;  // throws when absent
  bool contains(std::string_view key) const { return find(key) != nullptr; }
  // Arrays: append (turning null into an array).
  void push_back(Json v);
  std::size_t size() const;  // array/object length, 0 otherwise

  // Convenience for tolerant readers: the value when present and of that type, else def.
  double number_or(std::string_view key, double def) const;
  std::string string_or(std::string_view key, const std::string& def) const;

  bool operator==(const Json& o) const;

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  double num_ = 0;
  std::string str_;
  Array arr_;
  Object obj_;
};

// Throws prism3d::Error "SOURCE:LINE:COL: what was expected".
Json parse_json(std::string_view text, const std::string& source = "<json>");
Json read_json_file(const std::filesystem::path& path);
// indent < 0: one line. Non-finite numbers are written as null (JSON has no NaN).
std::string dump_json(const Json& value, int indent = 2);
// Written atomically, with a trailing newline.
void write_json_file(const std::filesystem::path& path, const Json& value, int indent = 2);

}  // namespace prism3d::io
