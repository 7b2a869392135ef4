// events.txt (`t x y p`), exposures.txt and the shared validation of event streams.
#include "core/io/events.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/events_h5.hpp"
#include "core/io/file_extension.hpp"
#include "core/io/byte_reader.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

// "# sensor W H" (written by us) gives the sensor size.
bool parse_sensor_comment(std::string_view line, int& w, int& h) {
  const auto tok = split_ws(line);
  if (tok.size() != 4 || tok[0] != "#" || tok[1] != "sensor") return false;
  return parse_number(tok[2], w) && parse_number(tok[3], h) && w > 0 && h > 0;
}

EventStream read_events_txt(const fs::path& path) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  EventStream ev;
  // ~8 bytes per event at least ("0 0 0 0\n"): a cheap reservation bound.
  const size_t guess = text.size() / 8;
  ev.t.reserve(guess);
  ev.x.reserve(guess);
  ev.y.reserve(guess);
  ev.p.reserve(guess);
  std::string_view line;
  bool first_data = true;
  while (r.next_line(line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '#') {
      int w = 0, h = 0;
      if (parse_sensor_comment(line, w, h)) ev.width = w, ev.height = h;
      continue;
    }
    const auto tok = split_ws(line);
    // The rpg_e2vid convention puts "WIDTH HEIGHT" on the first line.
    if (first_data && tok.size() == 2) {
      first_data = false;
      ev.width = parse_token<int>(r, tok[0], "sensor width");
      ev.height = parse_token<int>(r, tok[1], "sensor height");
      if (ev.width <= 0 || ev.height <= 0) r.fail("expected a positive sensor size");
      continue;
    }
    first_data = false;
    if (tok.size() != 4) r.fail("expected 't x y p', got " + std::to_string(tok.size()) + " fields");
    const double t = parse_token<double>(r, tok[0], "time t (seconds)");
    const auto x = parse_token<unsigned>(r, tok[1], "x");
    const auto y = parse_token<unsigned>(r, tok[2], "y");
    const auto p = parse_token<int>(r, tok[3], "polarity p");
    const size_t idx = ev.t.size();
    if (x > 65535 || y > 65535) r.fail("event " + std::to_string(idx) + ": coordinates exceed 65535");
    if (p != 0 && p != 1 && p != -1)
      r.fail("event " + std::to_string(idx) + ": expected polarity 0/1 or -1/+1, got " + std::to_string(p));
    if (idx > 0 && t < ev.t.back())
      r.fail("event " + std::to_string(idx) + ": time " + format_double(t) + " is before the previous event's " +
             format_double(ev.t.back()) + " (events must be time-sorted)");
    ev.t.push_back(t);
    ev.x.push_back(static_cast<std::uint16_t>(x));
    ev.y.push_back(static_cast<std::uint16_t>(y));
    ev.p.push_back(p == 1 ? 1 : -1);
  }
  validate_events(ev, path.string());
  return ev;
}

}  // namespace

void validate_events(const EventStream& ev, const std::string& source) {
  const size_t n = ev.t.size();
  if (ev.x.size() != n || ev.y.size() != n || ev.p.size() != n)
    throw Error(source + ": t, x, y and p have different lengths");
  if (ev.width < 0 || ev.height < 0) throw Error(source + ": negative sensor size");
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ev.t[i])) throw Error(source + ": event " + std::to_string(i) + ": non-finite time");
    if (i > 0 && ev.t[i] < ev.t[i - 1])
      throw Error(source + ": event " + std::to_string(i) + ": time " + format_double(ev.t[i]) +
                  " is before the previous event's " + format_double(ev.t[i - 1]) + " (events must be time-sorted)");
    if (ev.p[i] != 1 && ev.p[i] != -1)
      throw Error(source + ": event " + std::to_string(i) + ": polarity " + std::to_string(ev.p[i]) +
                  " (expected +1 or -1)");
    if (ev.width > 0 && ev.x[i] >= ev.width)
      throw Error(source + ": event " + std::to_string(i) + ": x = " + std::to_string(ev.x[i]) +
                  " is outside the sensor width " + std::to_string(ev.width));
    if (ev.height > 0 && ev.y[i] >= ev.height)
      throw Error(source + ": event " + std::to_string(i) + ": y = " + std::to_string(ev.y[i]) +
                  " is outside the sensor height " + std::to_string(ev.height));
  }
}

EventStream read_events(const fs::path& path) {
  const std::string e = lowercase_extension(path);
  if (e == ".txt") return read_events_txt(path);
  if (e == ".h5" || e == ".hdf5") return read_events_h5(path);
  throw Error(path.string() + ": unknown event file type (expected .txt or .h5)");
}

void write_events_txt(const fs::path& path, const EventStream& ev) {
  validate_events(ev, path.string());
  std::string out = "# events: t x y p (t in seconds, p in {-1,+1})\n";
  if (ev.width > 0 && ev.height > 0)
    out += "# sensor " + std::to_string(ev.width) + " " + std::to_string(ev.height) + "\n";
  out.reserve(out.size() + ev.size() * 24);
  for (size_t i = 0; i < ev.size(); ++i) {
    out += format_double(ev.t[i]);
    out += ' ';
    out += std::to_string(ev.x[i]);
    out += ' ';
    out += std::to_string(ev.y[i]);
    out += ev.p[i] > 0 ? " 1\n" : " -1\n";
  }
  write_file_atomic(path, out);
}

std::vector<Exposure> read_exposures(const fs::path& path) {
  const std::string text = read_file_bytes(path);
  TextReader r(text, path.string());
  std::vector<Exposure> out;
  std::string_view line;
  while (r.next_data_line(line)) {
    const auto tok = split_ws(line);
    if (tok.size() != 3) r.fail("expected 'NAME t_start t_end', got " + std::to_string(tok.size()) + " fields");
    Exposure e;
    e.name = std::string(tok[0]);
    e.t_start = parse_token<double>(r, tok[1], "t_start (seconds)");
    e.t_end = parse_token<double>(r, tok[2], "t_end (seconds)");
    if (e.t_end < e.t_start)
      r.fail("exposure of '" + e.name + "': t_end " + format_double(e.t_end) + " < t_start " +
             format_double(e.t_start));
    for (const auto& o : out)
      if (o.name == e.name) r.fail("duplicate exposure for '" + e.name + "'");
    out.push_back(std::move(e));
  }
  return out;
}

void write_exposures(const fs::path& path, const std::vector<Exposure>& exposures) {
  std::string out = "# NAME t_start t_end (seconds, clock of the events)\n";
  for (const auto& e : exposures) {
    if (e.name.empty() || e.name.find_first_of(" \t\r\n") != std::string::npos)
      throw Error(path.string() + ": cannot write exposure: name '" + e.name + "' is empty or contains whitespace");
    if (!std::isfinite(e.t_start) || !std::isfinite(e.t_end) || e.t_end < e.t_start)
      throw Error(path.string() + ": cannot write exposure of '" + e.name + "': need finite t_start <= t_end");
    out += e.name + " " + format_double(e.t_start) + " " + format_double(e.t_end) + "\n";
  }
  write_file_atomic(path, out);
}

}  // namespace prism3d::io
