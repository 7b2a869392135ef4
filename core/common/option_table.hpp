#pragma once
// One table per option group, after graphdeco's ParamGroup: each row is at once a command-line flag,
// its --help line (the default read from the struct, never retyped), a config.json key and, where
// marked, a setting the studio may change while a run goes on. The command-line reader is
// app::read_options (app/args.hpp), the JSON round trip core/io/option_json.hpp.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/common/enum_names.hpp"
#include "core/common/error.hpp"

namespace prism3d {

// A member of T (or of a sub-options struct inside T) of type M.
template <class T, class M>
struct FieldRef {
  std::function<M&(T&)> ref;
  M& operator()(T& c) const { return ref(c); }
  const M& operator()(const T& c) const { return ref(const_cast<T&>(c)); }
};

// An enum member, seen through its names (PRISM3D_ENUM_NAMES).
template <class T>
struct ChoiceField {
  std::function<const char*(const T&)> get;
  std::function<void(T&, std::string_view)> set;  // throws Error for an unknown name
  std::string choices;                            // "a | b | c"
};

template <class T>
using OptionField = std::variant<FieldRef<T, bool>, FieldRef<T, int>, FieldRef<T, std::uint64_t>, FieldRef<T, double>,
                                 FieldRef<T, std::string>, ChoiceField<T>>;

// What a live setting may depend on besides its value: how far the running job is.
struct LiveContext {
  int iteration = 0;  // iterations done so far
};

template <class T>
struct Option {
  std::string flag;  // on the command line as --flag ("" = config.json only)
  std::string key;   // config.json key and live-setting name ("" = command line only)
  std::string meta;  // value placeholder in --help ("N", "KIND"); unused for a switch
  std::string help;  // one line; the choices and the default are appended from the table and the struct
  OptionField<T> field;
  std::vector<std::function<std::string(const T&)>> checks;  // each: "" when fine, else what is wrong
  std::function<void(T&, double, const LiveContext&)> live;  // null: not settable while running
  bool negated = false;                                      // a switch whose flag turns its member off (--no-features)

  bool is_switch() const { return std::holds_alternative<FieldRef<T, bool>>(field); }
  bool is_choice() const { return std::holds_alternative<ChoiceField<T>>(field); }

  // "--flag must be >= lo NOTE" for a value below lo.
  Option at_least(double lo, std::string note = "") && {
    checks.push_back([f = field, lo, note](const T& c) {
      if (number_of(f, c) >= lo) return std::string();
      const std::string s = "must be >= " + format_number(lo);
      return note.empty() ? s : s + " " + note;
    });
    return std::move(*this);
  }
  // "--flag must be in [lo, hi]" outside it.
  Option within(double lo, double hi) && {
    checks.push_back([f = field, lo, hi](const T& c) {
      const double v = number_of(f, c);
      if (v >= lo && v <= hi) return std::string();
      return "must be in [" + format_number(lo) + ", " + format_number(hi) + "]";
    });
    return std::move(*this);
  }
  Option negate() && {
    negated = true;
    return std::move(*this);
  }
  Option live_set(std::function<void(T&, double, const LiveContext&)> setter) && {
    live = std::move(setter);
    return std::move(*this);
  }

  // The member as a number (switches 0/1; text and choices 0).
  static double number_of(const OptionField<T>& field, const T& c) {
    return std::visit(
        [&](const auto& f) -> double {
          using F = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<F, ChoiceField<T>> || std::is_same_v<F, FieldRef<T, std::string>>)
            return 0;
          else
            return static_cast<double>(f(c));
        },
        field);
  }
  static std::string format_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
};

template <class T>
using OptionTable = std::vector<Option<T>>;

// A row for the member that `ref` returns.
template <class T, class M>
Option<T> option_at(std::string flag, std::string key, std::function<M&(T&)> ref, std::string meta, std::string help) {
  Option<T> o{std::move(flag), std::move(key), std::move(meta), std::move(help), {}, {}, {}};
  if constexpr (NamedEnum<M>) {
    o.field = ChoiceField<T>{[ref](const T& c) { return enum_to_string(ref(const_cast<T&>(c))); },
                             [ref](T& c, std::string_view s) { ref(c) = from_string<M>(s); }, enum_choices<M>()};
  } else {
    o.field = FieldRef<T, M>{std::move(ref)};
  }
  return o;
}

// A row for member m: flag and key may be "" (not on the command line / not saved).
template <class T, class M>
Option<T> option(std::string flag, std::string key, M T::*m, std::string meta, std::string help) {
  return option_at<T, M>(
      std::move(flag), std::move(key), [m](T& c) -> M& { return c.*m; }, std::move(meta), std::move(help));
}

// A row for member m of the sub-options struct `group` (COLMAP-style nested options).
template <class T, class S, class M>
Option<T> option(std::string flag, std::string key, S T::*group, M S::*m, std::string meta, std::string help) {
  return option_at<T, M>(
      std::move(flag), std::move(key), [group, m](T& c) -> M& { return (c.*group).*m; }, std::move(meta),
      std::move(help));
}

// The member as text: what --help shows as the default and what a text row saves.
template <class T>
std::string option_text(const Option<T>& o, const T& c) {
  return std::visit(
      [&](const auto& f) -> std::string {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, ChoiceField<T>>)
          return f.get(c);
        else if constexpr (std::is_same_v<F, FieldRef<T, std::string>>)
          return f(c);
        else if constexpr (std::is_same_v<F, FieldRef<T, bool>>)
          return f(c) ? "on" : "off";
        else if constexpr (std::is_same_v<F, FieldRef<T, double>>)
          return Option<T>::format_number(f(c));
        else
          return std::to_string(f(c));
      },
      o.field);
}

// Sets the member from command-line text; throws prism3d::Error saying what was expected.
template <class T>
void parse_option_text(const Option<T>& o, T& c, std::string_view text) {
  std::visit(
      [&](const auto& f) {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, ChoiceField<T>>) {
          f.set(c, text);
        } else if constexpr (std::is_same_v<F, FieldRef<T, std::string>>) {
          f(c) = std::string(text);
        } else if constexpr (std::is_same_v<F, FieldRef<T, bool>>) {
          if (text == "1" || text == "true" || text == "on" || text == "yes")
            f(c) = true;
          else if (text == "0" || text == "false" || text == "off" || text == "no")
            f(c) = false;
          else
            throw Error("expects on or off, got '" + std::string(text) + "'");
        } else if constexpr (std::is_same_v<F, FieldRef<T, double>>) {
          try {
            size_t used = 0;
            const std::string s(text);
            const double v = std::stod(s, &used);
            if (used != s.size()) throw Error("trailing characters");
            f(c) = v;
          } catch (const std::exception&) {
            throw Error("expects a number, got '" + std::string(text) + "'");
          }
        } else {
          // int, and uint64 seeds, which the command line reads as an integer and wraps as before.
          using V = std::conditional_t<std::is_same_v<F, FieldRef<T, int>>, int, std::int64_t>;
          V v = 0;
          auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
          if (ec != std::errc() || p != text.data() + text.size())
            throw Error("expects an integer, got '" + std::string(text) + "'");
          f(c) = static_cast<std::remove_reference_t<decltype(f(c))>>(v);
        }
      },
      o.field);
}

// Throws prism3d::Error "--flag must be ..." for the first row whose check fails.
template <class T>
void check_options(const OptionTable<T>& rows, const T& c) {
  for (const auto& o : rows)
    for (const auto& check : o.checks)
      if (std::string what = check(c); !what.empty())
        throw Error("--" + (o.flag.empty() ? o.key : o.flag) + " " + what);
}

// One line per command-line row: "  --flag META          help: choices (default)".
template <class T>
std::string options_help(const OptionTable<T>& rows, const T& defaults) {
  std::string out;
  for (const auto& o : rows) {
    if (o.flag.empty()) continue;
    std::string head = "--" + o.flag + (o.is_switch() || o.meta.empty() ? "" : " " + o.meta);
    if (head.size() < 21) head.resize(21, ' ');
    std::string line = "  " + head + " " + o.help;
    if (const auto* ch = std::get_if<ChoiceField<T>>(&o.field)) line += ": " + ch->choices;
    if (!o.is_switch()) {
      const std::string def = option_text(o, defaults);
      if (!def.empty()) line += " (" + def + ")";
    }
    out += line + "\n";
  }
  return out;
}

// The row that the studio may set live under `name`, or null.
template <class T>
const Option<T>* find_live_option(const OptionTable<T>& rows, std::string_view name) {
  for (const auto& o : rows)
    if (o.live && o.key == name) return &o;
  return nullptr;
}

// "a, b, c": the live-setting names, in table order.
template <class T>
std::string live_option_names(const OptionTable<T>& rows) {
  std::string out;
  for (const auto& o : rows)
    if (o.live) out += (out.empty() ? "" : ", ") + o.key;
  return out;
}

}  // namespace prism3d
