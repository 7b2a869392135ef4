#pragma once
// Names of an enum's values, declared once per enum: they give its to_string, from_string and the
// list of choices that --help and error messages print.
#include <array>
#include <string>
#include <string_view>
#include <type_traits>

#include "core/common/error.hpp"

namespace prism3d {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// An enum takes part by writing PRISM3D_ENUM_NAMES(Enum, {Enum::kA, "a"}, ...) right after it, in
// its own namespace, so that argument-dependent lookup finds its enum_names and to_string. A value
// listed again later gets an accepted alias ("color" after "colour"); its first name is the one shown.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  enum_names(e);
};

template <NamedEnum E>
const char* enum_to_string(E value) {
  for (const auto& n : enum_names(E{}))
    if (n.value == value) return n.name;
  return "?";
}

// "a | b | c": the first name of every value, in table order.
template <NamedEnum E>
std::string enum_choices() {
  std::string out;
  for (const auto& n : enum_names(E{}))
    if (enum_to_string(n.value) == std::string_view(n.name)) out += (out.empty() ? "" : " | ") + std::string(n.name);
  return out;
}

// The value named `text`; throws prism3d::Error "unknown value 'x' (a | b | c)" otherwise.
template <NamedEnum E>
E from_string(std::string_view text) {
  for (const auto& n : enum_names(E{}))
    if (text == n.name) return n.value;
  throw Error("unknown value '" + std::string(text) + "' (" + enum_choices<E>() + ")");
}

}  // namespace prism3d

#define PRISM3D_ENUM_NAMES(E, ...)                                                              \
  constexpr auto enum_names(E) { return std::to_array<::prism3d::EnumName<E>>({__VA_ARGS__}); } \
  inline const char* to_string(E value) { return ::prism3d::enum_to_string(value); }
