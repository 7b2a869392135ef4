#pragma once
// GLSL sources from shaders/, embedded at build time (generated shaders_embedded.cpp).
#include <string_view>

namespace prism3d::ui {

// The text of shaders/NAME, or nullptr when there is no such file.
const char* find_shader_source(std::string_view name);

}  // namespace prism3d::ui
