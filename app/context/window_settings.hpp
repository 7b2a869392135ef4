#pragma once
// Where the studio window opens: a size that fits the monitor's work area (the screen less task
// bars and docks), the size it had when it was last closed (a small settings file), and the
// monitor's content scale (HiDPI).
#include <filesystem>
#include <optional>

namespace prism3d::app {

struct WindowSize {
  int width = 0, height = 0;
  bool operator==(const WindowSize&) const = default;
};

struct WorkArea {
  int x = 0, y = 0, width = 0, height = 0;
};

// The studio's size before any is remembered, in screen coordinates at content scale 1.
inline constexpr WindowSize kDefaultWindowSize{1280, 800};

// `want` shrunk (aspect kept) to fit the work area less a margin for the window's decorations,
// never below 480x320 unless the area itself is smaller. An empty area leaves `want` as it is.
WindowSize fit_window_size(WindowSize want, const WorkArea& area);

// $XDG_CONFIG_HOME/prism3d/studio.json, else ~/.config/prism3d/studio.json; empty when neither
// variable is set.
std::filesystem::path studio_settings_path();

// The remembered size: nullopt when the file is absent; a broken file prints one line naming it
// and is treated as absent (the studio still opens).
std::optional<WindowSize> read_window_size(const std::filesystem::path& file);
// Written atomically (core/io/atomic_file.hpp); throws prism3d::Error naming the file on failure.
void write_window_size(const std::filesystem::path& file, WindowSize size);

}  // namespace prism3d::app
