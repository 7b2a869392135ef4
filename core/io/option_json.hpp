#pragma once
// An option table's config.json round trip (core/common/option_table.hpp): every row with a key,
// in table order; switches as booleans, numbers as numbers, text and choices as strings.
#include <cstdint>
#include <string>
#include <type_traits>

#include "core/common/error.hpp"
#include "core/common/option_table.hpp"
#include "core/io/json.hpp"

namespace prism3d::io {

template <class T>
Json options_to_json(const OptionTable<T>& rows, const T& c) {
  Json j = Json::object();
  for (const auto& o : rows) {
    if (o.key.empty()) continue;
    j[o.key] = std::visit(
        [&](const auto& f) -> Json {
          using F = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<F, ChoiceField<T>>)
            return Json(f.get(c));
          else if constexpr (std::is_same_v<F, FieldRef<T, std::uint64_t>>)
            return Json(static_cast<double>(f(c)));
          else
            return Json(f(c));
        },
        o.field);
  }
  return j;
}

// Missing keys keep what c holds; a wrong type or an unknown choice throws prism3d::Error
// "config key 'KEY': ...".
template <class T>
void options_from_json(const OptionTable<T>& rows, const Json& j, T& c) {
  for (const auto& o : rows) {
    if (o.key.empty()) continue;
    const Json* v = j.find(o.key);
    if (!v) continue;
    try {
      std::visit(
          [&](const auto& f) {
            using F = std::decay_t<decltype(f)>;
            if constexpr (std::is_same_v<F, ChoiceField<T>>)
              f.set(c, v->as_string());
            else if constexpr (std::is_same_v<F, FieldRef<T, bool>>)
              f(c) = v->as_bool();
            else if constexpr (std::is_same_v<F, FieldRef<T, int>>)
              f(c) = static_cast<int>(v->as_int());
            else if constexpr (std::is_same_v<F, FieldRef<T, std::uint64_t>>)
              f(c) = static_cast<std::uint64_t>(v->as_int());
            else if constexpr (std::is_same_v<F, FieldRef<T, double>>)
              f(c) = v->as_number();
            else
              f(c) = v->as_string();
          },
          o.field);
    } catch (const Error& e) {
      throw Error("config key '" + o.key + "': " + e.what());
    }
  }
}

}  // namespace prism3d::io
