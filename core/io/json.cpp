#include "core/io/json.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"

namespace prism3d::io {

namespace {
const char* type_name(Json::Type t) {
  switch (t) {
    case Json::Type::kNull: return "null";
    case Json::Type::kBool: return "a boolean";
    case Json::Type::kNumber: return "a number";
    case Json::Type::kString: return "a string";
    case Json::Type::kArray: return "an array";
    case Json::Type::kObject: return "an object";
  }
  return "?";
}
[[noreturn]] void type_error(Json::Type want, Json::Type got) {
  throw Error(std::string("JSON: expected ") + type_name(want) + ", got " + type_name(got));
}
}  // namespace

bool Json::as_bool() const {
  if (type_ != Type::kBool) type_error(Type::kBool, type_);
  return bool_;
}
double Json::as_number() const {
  if (type_ != Type::kNumber) type_error(Type::kNumber, type_);
  return num_;
}
std::int64_t Json::as_int() const {
  const double v = as_number();
  if (v != std::floor(v) || std::abs(v) > 9007199254740992.0)
    throw Error("JSON: expected an integer, got " + format_double(v));
  return static_cast<std::int64_t>(v);
}
const std::string& Json::as_string() const {
  if (type_ != Type::kString) type_error(Type::kString, type_);
  return str_;
}
const Json::Array& Json::as_array() const {
  if (type_ != Type::kArray) type_error(Type::kArray, type_);
  return arr_;
}
Json::Array& Json::as_array() {
  if (type_ != Type::kArray) type_error(Type::kArray, type_);
  return arr_;
}
const Json::Object& Json::as_object() const {
  if (type_ != Type::kObject) type_error(Type::kObject, type_);
  return obj_;
}
Json::Object& Json::as_object() {
  if (type_ != Type::kObject) type_error(Type::kObject, type_);
  return obj_;
}

const Json* Json::find(std::string_view key) const {
  if (type_ != Type::kObject) return nullptr;
  for (const auto& [k, v] : obj_)
    if (k == key) return &v;
  return nullptr;
}
Json& Json::operator[](std::string_view key) {
  if (type_ == Type::kNull) type_ = Type::kObject;
  for (auto& [k, v] : as_object())
    if (k == key) return v;
  obj_.emplace_back(std::string(key), Json());
  return obj_.back().second;
}
const Json& Json::at(std::string_view key) const {
  const Json* v = find(key);
  if (!v) throw Error("JSON: missing key '" + std::string(key) + "'");
  return *v;
}
void Json::push_back(Json v) {
  if (type_ == Type::kNull) type_ = Type::kArray;
  as_array().push_back(std::move(v));
}
std::size_t Json::size() const {
  return type_ == Type::kArray ? arr_.size() : type_ == Type::kObject ? obj_.size() : 0;
}
double Json::number_or(std::string_view key, double def) const {
  const Json* v = find(key);
  return v && v->is_number() ? v->num_ : def;
}
std::string Json::string_or(std::string_view key, const std::string& def) const {
  const Json* v = find(key);
  return v && v->is_string() ? v->str_ : def;
}
bool Json::operator==(const Json& o) const {
  if (type_ != o.type_) return false;
  switch (type_) {
    case Type::kNull: return true;
    case Type::kBool: return bool_ == o.bool_;
    case Type::kNumber: return num_ == o.num_;
    case Type::kString: return str_ == o.str_;
    case Type::kArray: return arr_ == o.arr_;
    case Type::kObject: return obj_ == o.obj_;
  }
  return false;
}

namespace {

constexpr int kMaxDepth = 256;

class Parser {
 public:
  Parser(std::string_view s, const std::string& src) : s_(s), src_(src) {}

  Json parse_document() {
    skip_ws();
    Json v = value(0);
    skip_ws();
    if (i_ != s_.size()) fail("expected end of input after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    size_t line = 1, col = 1;
    for (size_t k = 0; k < i_ && k < s_.size(); ++k) {
      if (s_[k] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    throw Error(src_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
  }
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void literal(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) fail("invalid literal (expected '" + std::string(word) + "')");
    i_ += word.size();
  }

  Json value(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than " + std::to_string(kMaxDepth));
    if (i_ >= s_.size()) fail("unexpected end of input: expected a value");
    const char c = s_[i_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Json(string());
    if (c == 't') {
      literal("true");
      return Json(true);
    }
    if (c == 'f') {
      literal("false");
      return Json(false);
    }
    if (c == 'n') {
      literal("null");
      return Json();
    }
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    fail(std::string("unexpected character '") + c + "': expected a value");
  }

  Json object(int depth) {
    ++i_;
    Json o = Json::object();
    skip_ws();
    if (eat('}')) return o;
    for (;;) {
      skip_ws();
      if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string key");
      std::string key = string();
      skip_ws();
      if (!eat(':')) fail("expected ':' after an object key");
      skip_ws();
      if (o.find(key)) fail("duplicate key '" + key + "'");
      Json v = value(depth + 1);
      o.as_object().emplace_back(std::move(key), std::move(v));
      skip_ws();
      if (eat(',')) continue;
      if (eat('}')) return o;
      fail("expected ',' or '}' in an object");
    }
  }

  Json array(int depth) {
    ++i_;
    Json a = Json::array();
    skip_ws();
    if (eat(']')) return a;
    for (;;) {
      skip_ws();
      a.push_back(value(depth + 1));
      skip_ws();
      if (eat(',')) continue;
      if (eat(']')) return a;
      fail("expected ',' or ']' in an array");
    }
  }

  unsigned hex4() {
    if (i_ + 4 > s_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= c - '0';
      else if (c >= 'a' && c <= 'f')
        v |= c - 'a' + 10;
      else if (c >= 'A' && c <= 'F')
        v |= c - 'A' + 10;
      else
        fail("bad hex digit in \\u escape");
    }
    return v;
  }
  static void put_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80)
      out += char(cp);
    else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  std::string string() {
    ++i_;  // opening quote
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) {
        --i_;
        fail("control character in a string (must be escaped)");
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) fail("unterminated escape");
      const char e = s_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (!(eat('\\') && eat('u'))) fail("expected a low surrogate after a high surrogate");
            const unsigned lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("invalid low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("unpaired low surrogate");
          }
          put_utf8(out, cp);
          break;
        }
        default: --i_; fail(std::string("invalid escape '\\") + e + "'");
      }
    }
  }

  Json number() {
    const size_t b = i_;
    eat('-');
    if (eat('0')) {
    } else if (i_ < s_.size() && s_[i_] >= '1' && s_[i_] <= '9') {
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    } else {
      fail("invalid number: expected a digit");
    }
    if (eat('.')) {
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_])))
        fail("invalid number: expected a digit after '.'");
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (!eat('+')) eat('-');
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_])))
        fail("invalid number: expected an exponent");
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    double v = 0;
    auto r = std::from_chars(s_.data() + b, s_.data() + i_, v);
    if (r.ec == std::errc::result_out_of_range || !std::isfinite(v)) {
      i_ = b;
      fail("number out of range");
    }
    if (r.ec != std::errc() || r.ptr != s_.data() + i_) {
      i_ = b;
      fail("invalid number");
    }
    return Json(v);
  }

  std::string_view s_;
  const std::string& src_;
  size_t i_ = 0;
};

void dump_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += char(c);
        }
    }
  }
  out += '"';
}

void dump_value(std::string& out, const Json& v, int indent, int level) {
  auto newline = [&](int lvl) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<size_t>(indent) * lvl, ' ');
  };
  switch (v.type()) {
    case Json::Type::kNull: out += "null"; break;
    case Json::Type::kBool: out += v.as_bool() ? "true" : "false"; break;
    case Json::Type::kNumber: {
      const double d = v.as_number();
      if (!std::isfinite(d))
        out += "null";
      else if (d == std::floor(d) && std::abs(d) < 9007199254740992.0)
        out += std::to_string(static_cast<std::int64_t>(d));
      else
        out += format_double(d);
      break;
    }
    case Json::Type::kString: dump_string(out, v.as_string()); break;
    case Json::Type::kArray: {
      const auto& a = v.as_array();
      if (a.empty()) {
        out += "[]";
        break;
      }
      // Short arrays of scalars (vectors, boxes) stay on one line.
      const bool flat = a.size() <= 16 &&
                        std::all_of(a.begin(), a.end(), [](const Json& e) { return !e.is_array() && !e.is_object(); });
      if (flat && indent >= 0) {
        out += '[';
        for (size_t k = 0; k < a.size(); ++k) {
          if (k) out += ", ";
          dump_value(out, a[k], indent, level + 1);
        }
        out += ']';
        break;
      }
      out += '[';
      for (size_t k = 0; k < a.size(); ++k) {
        if (k) out += indent < 0 ? ", " : ",";
        newline(level + 1);
        dump_value(out, a[k], indent, level + 1);
      }
      newline(level);
      out += ']';
      break;
    }
    case Json::Type::kObject: {
      const auto& o = v.as_object();
      if (o.empty()) {
        out += "{}";
        break;
      }
      out += '{';
      for (size_t k = 0; k < o.size(); ++k) {
        if (k) out += indent < 0 ? ", " : ",";
        newline(level + 1);
        dump_string(out, o[k].first);
        out += ": ";
        dump_value(out, o[k].second, indent, level + 1);
      }
      newline(level);
      out += '}';
      break;
    }
  }
}

}  // namespace

Json parse_json(std::string_view text, const std::string& source) { return Parser(text, source).parse_document(); }

Json read_json_file(const std::filesystem::path& path) { return parse_json(read_file_bytes(path), path.string()); }

std::string dump_json(const Json& value, int indent) {
  std::string out;
  dump_value(out, value, indent, 0);
  return out;
}

void write_json_file(const std::filesystem::path& path, const Json& value, int indent) {
  write_file_atomic(path, dump_json(value, indent) + "\n");
}

}  // namespace prism3d::io
