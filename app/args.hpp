#pragma once
// A small command-line parser: positionals plus `--name value`, `--name=value` and `--flag`.
// Every option a command reads is recorded; unknown options are a usage error (exit 2).
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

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

}  // namespace prism3d::app
