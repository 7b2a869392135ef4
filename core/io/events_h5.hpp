// The events.h5 reader (docs/formats.md#events); io::read_events picks it by extension.
#pragma once

#include <filesystem>

#include "core/io/events.hpp"

namespace prism3d::io {

// Reads in a child process (child_process.hpp): libhdf5 1.10 can crash on a corrupt file, and
// that becomes an Error naming the file.
EventStream read_events_h5(const std::filesystem::path& path);

// The same read in this process; for the fuzz target, which needs the parser's coverage.
EventStream read_events_h5_in_process(const std::filesystem::path& path);

}  // namespace prism3d::io
