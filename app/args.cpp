#include "app/args.hpp"

#include <limits>

#include <charconv>
#include <sstream>

namespace prism3d::app {

Args::Args(std::vector<std::string> tokens) : tokens_(std::move(tokens)) { parse(); }

// Options are parsed greedily: `--name value` when the next token is not an option. A flag that
// is followed by a positional must therefore be written last or as `--flag=1`; flag() accepts both.
void Args::parse() {
  for (size_t i = 0; i < tokens_.size(); ++i) {
    const std::string& tok = tokens_[i];
    if (tok == "--help" || tok == "-h") {
      help_ = true;
    } else if (tok.rfind("--", 0) == 0 && tok.size() > 2) {
      std::string body = tok.substr(2);
      auto eq = body.find('=');
      if (eq != std::string::npos) {
        options_[body.substr(0, eq)] = body.substr(eq + 1);
      } else if (i + 1 < tokens_.size() && tokens_[i + 1].rfind("--", 0) != 0) {
        options_[body] = tokens_[++i];
      } else {
        options_[body] = std::nullopt;
      }
    } else {
      positionals_.push_back(tok);
    }
  }
}

bool Args::flag(const std::string& name) {
  read_.insert(name);
  auto it = options_.find(name);
  if (it == options_.end()) return false;
  if (!it->second) return true;
  const std::string v = *it->second;
  if (v == "1" || v == "true" || v == "on" || v == "yes") return true;
  if (v == "0" || v == "false" || v == "off" || v == "no") return false;
  // `--flag POSITIONAL`: the value was really a positional argument.
  positionals_.push_back(v);
  it->second.reset();
  return true;
}

std::optional<std::string> Args::get(const std::string& name) {
  read_.insert(name);
  auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  if (!it->second) throw UsageError("option --" + name + " needs a value");
  return it->second;
}

std::vector<std::string> Args::get_list(const std::string& name, const std::string& def) {
  std::vector<std::string> out;
  std::stringstream in(get_or(name, def));
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string Args::get_or(const std::string& name, const std::string& def) {
  auto v = get(name);
  return v ? *v : def;
}

int Args::get_int(const std::string& name, int def) {
  auto v = get(name);
  if (!v) return def;
  int out = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || p != v->data() + v->size())
    throw UsageError("option --" + name + " expects an integer, got '" + *v + "'");
  return out;
}

double Args::get_double(const std::string& name, double def) {
  auto v = get(name);
  if (!v) return def;
  try {
    size_t used = 0;
    double out = std::stod(*v, &used);
    if (used != v->size()) throw std::invalid_argument("trailing");
    return out;
  } catch (const std::exception&) {
    throw UsageError("option --" + name + " expects a number, got '" + *v + "'");
  }
}

const std::string& Args::positional(size_t i, const std::string& what) {
  if (i >= positionals_.size()) throw UsageError("missing argument: " + what);
  return positionals_[i];
}

void Args::finish() const {
  for (const auto& [name, value] : options_)
    if (!read_.count(name)) throw UsageError("unknown option --" + name);
}

std::vector<int> parse_int_list(const std::string& option, const std::string& text, int min_value, bool suffixes) {
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      long long v = std::stoll(item, &used);
      if (suffixes && used + 1 == item.size() && (item.back() == 'k' || item.back() == 'M'))
        v *= item.back() == 'k' ? 1000 : 1000000, ++used;
      if (used != item.size() || v < min_value || v > std::numeric_limits<int>::max())
        throw std::invalid_argument("bad");
      out.push_back(static_cast<int>(v));
    } catch (const std::exception&) {
      throw UsageError("--" + option + ": expected comma-separated integers >= " + std::to_string(min_value) +
                       (suffixes ? " (k and M suffixes allowed)" : "") + ", got '" + text + "'");
    }
  }
  if (out.empty()) throw UsageError("--" + option + ": expected a comma-separated list, got '" + text + "'");
  return out;
}

}  // namespace prism3d::app
