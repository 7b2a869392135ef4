#include "core/synth/x_display.hpp"

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "core/common/error.hpp"
#include "core/common/log.hpp"

namespace prism3d::synth {

XDisplay::XDisplay() {
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name)
    throw Error(
        "synth: no X display (DISPLAY is unset) and Debian's VTK renders only through X; run under "
        "xvfb-run -a -s \"-screen 0 1280x800x24\" prism3d synth ...");
  std::chrono::milliseconds wait(100);
  for (int attempt = 1;; ++attempt) {
    display_ = XOpenDisplay(name);
    if (display_) return;
    if (attempt == kAttempts)
      throw Error("synth: cannot connect to the X display " + std::string(name) + " (" + std::to_string(kAttempts) +
                  " tries over 3 s); is the X server (Xvfb) running?");
    ++retries_;
    logf(LogLevel::kWarning, "synth: X connection retry %d of %d: display %s refused the connection", retries_,
         kAttempts - 1, name);
    std::this_thread::sleep_for(wait);
    wait *= 2;
  }
}

XDisplay::~XDisplay() {
  if (display_) XCloseDisplay(static_cast<Display*>(display_));
}

}  // namespace prism3d::synth
