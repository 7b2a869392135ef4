#pragma once
// Event streams (docs/formats.md#events): events.txt (`t x y p`, seconds) and DSEC-like events.h5
// (events/t in microseconds + optional t_offset, events/x, events/y, events/p), and the
// per-image exposure windows of events/exposures.txt (`NAME t_start t_end`).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism3d::io {

struct EventStream {
  int width = 0;  // sensor size; 0 when unknown (then taken from the images)
  int height = 0;
  std::vector<double> t;  // seconds, non-decreasing
  std::vector<std::uint16_t> x;
  std::vector<std::uint16_t> y;
  std::vector<std::int8_t> p;  // +1 / -1
  std::size_t size() const { return t.size(); }
};

struct Exposure {
  std::string name;
  double t_start = 0;
  double t_end = 0;
};

// By extension (.txt or .h5). Validates ordering, polarity and (when known) sensor bounds;
// an out-of-order or out-of-range event is an error naming the file and the event index.
EventStream read_events(const std::filesystem::path& path);
// The checks read_events applies (lengths, finiteness, order, polarity ±1, bounds); `source`
// names the data in the message.
void validate_events(const EventStream& events, const std::string& source);
void write_events_txt(const std::filesystem::path& path, const EventStream& events);
// events/t is written as int64 microseconds (times are rounded to 1 µs).
void write_events_h5(const std::filesystem::path& path, const EventStream& events);

std::vector<Exposure> read_exposures(const std::filesystem::path& path);
void write_exposures(const std::filesystem::path& path, const std::vector<Exposure>& exposures);

}  // namespace prism3d::io
