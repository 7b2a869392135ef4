#pragma once
// The one exception type of PRISM3D: thrown at I/O and user-input boundaries. Its message names
// the file (or option), where in it (line or byte offset), and what was expected, so that the CLI
// can print it as one line and exit with code 1.
#include <stdexcept>
#include <string>

namespace prism3d {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace prism3d
