#pragma once
// A small command-line parser: positionals plus `--name value`, `--name=value` and `--flag`.
// Every option a command reads is recorded; unknown options are a usage error (exit 2).
#include <algorithm>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/option_table.hpp"

namespace prism3d::app {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(std::vector<std::string> tokens);

  // Declares boolean flags (no value) before reading; all others take a value.
  bool flag(const std::string& name);
  std::optional<std::string> get(const std::string& name);
  std::string get_or(const std::string& name, const std::string& def);
  // A comma-separated list (`--methods builtin,colmap`); empty items are skipped.
  std::vector<std::string> get_list(const std::string& name, const std::string& def);
  int get_int(const std::string& name, int def);
  double get_double(const std::string& name, double def);
  // An enum by its names (PRISM3D_ENUM_NAMES); an unknown one is a UsageError listing the choices.
  template <NamedEnum E>
  E get_choice(const std::string& name, E def) {
    const auto v = get(name);
    if (!v) return def;
    try {
      return from_string<E>(*v);
    } catch (const Error& e) {
      throw UsageError("--" + name + ": " + e.what());
    }
  }
  std::vector<std::string>& positionals() { return positionals_; }
  const std::string& positional(size_t i, const std::string& what);
  bool wants_help() const { return help_; }
  // Throws UsageError naming the first option that no one read.
  void finish() const;

 private:
  void parse();
  std::vector<std::string> tokens_;
  std::vector<std::string> positionals_;
  std::map<std::string, std::optional<std::string>> options_;
  mutable std::set<std::string> read_;
  bool help_ = false;
  bool parsed_ = false;
};

// "a,b,c" as integers >= min_value ("5k" and "1M" allowed when suffixes); a bad item is a UsageError
// naming --option and the text.
std::vector<int> parse_int_list(const std::string& option, const std::string& text, int min_value,
                                bool suffixes = false);

// Reads every row of an option table that has a flag into c (a switch can only turn its member on, or
// off when negated),
// except the flags in `skip` (ones the command itself owns), then runs the rows' checks. Bad values
// are UsageErrors naming the flag.
template <class T>
void read_options(Args& a, const OptionTable<T>& rows, T& c, std::initializer_list<std::string_view> skip = {}) {
  for (const auto& o : rows) {
    if (o.flag.empty() || std::find(skip.begin(), skip.end(), o.flag) != skip.end()) continue;
    if (o.is_switch()) {
      if (a.flag(o.flag)) std::get<FieldRef<T, bool>>(o.field)(c) = !o.negated;
    } else if (auto v = a.get(o.flag)) {
      try {
        parse_option_text(o, c, *v);
      } catch (const Error& e) {
        throw UsageError("--" + o.flag + ": " + e.what());
      }
    }
  }
  try {
    check_options(rows, c);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace prism3d::app
