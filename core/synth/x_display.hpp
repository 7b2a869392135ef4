#pragma once
// The X connection the VTK renderer draws through. Debian's VTK opens $DISPLAY itself and aborts
// the whole process when that first connection fails ("bad X server connection"), which Xvfb
// has done under heavy load. So the connection is opened here, retried a few times with a short
// backoff (each retry logged as a warning), and handed to VTK; a display that stays unreachable
// is a prism3d::Error naming it instead of an abort.
namespace prism3d::synth {

class XDisplay {
 public:
  // Opens $DISPLAY (tries up to kAttempts times). Throws prism3d::Error when DISPLAY is unset or
  // the server never answers.
  XDisplay();
  ~XDisplay();  // closes the connection
  XDisplay(const XDisplay&) = delete;
  XDisplay& operator=(const XDisplay&) = delete;

  void* handle() const { return display_; }  // an Xlib Display*
  int retries() const { return retries_; }   // failed attempts before the connection opened

  static constexpr int kAttempts = 6;  // waits 0.1, 0.2, 0.4, 0.8, 1.6 s between them (3.1 s in all)

 private:
  void* display_ = nullptr;
  int retries_ = 0;
};

}  // namespace prism3d::synth
