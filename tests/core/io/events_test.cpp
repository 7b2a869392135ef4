// Event streams (txt and h5) and exposure windows: round trips, conventions, validation.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "core/io/events.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;

EventStream make_events() {
  EventStream e;
  e.width = 32;
  e.height = 24;
  for (int i = 0; i < 50; ++i) {
    e.t.push_back(0.001 * i + 0.000123 * (i % 3 == 0));
    e.x.push_back(static_cast<std::uint16_t>(i % 32));
    e.y.push_back(static_cast<std::uint16_t>((i * 7) % 24));
    e.p.push_back(i % 2 ? 1 : -1);
  }
  for (size_t i = 1; i < e.t.size(); ++i) e.t[i] = std::max(e.t[i], e.t[i - 1]);
  return e;
}

void expect_same(const EventStream& a, const EventStream& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.p, b.p);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a.t[i], b.t[i], tol) << i;
}

TEST(Events, TxtRoundTripIsExact) {
  ScratchDir dir;
  const auto e = make_events();
  write_events_txt(dir / "events.txt", e);
  expect_same(e, read_events(dir / "events.txt"), 0.0);
}

TEST(Events, H5RoundTripAtMicroseconds) {
  ScratchDir dir;
  const auto e = make_events();
  write_events_h5(dir / "events.h5", e);
  const auto r = read_events(dir / "events.h5");
  expect_same(e, r, 1e-12);  // whole microseconds: only the decimal-to-double rounding differs
  EventStream empty;
  write_events_h5(dir / "empty.h5", empty);
  EXPECT_EQ(read_events(dir / "empty.h5").size(), 0u);
}

TEST(Events, TxtConventions) {
  ScratchDir dir;
  // rpg_e2vid header line "W H", 0/1 polarity, comments, blank lines, CRLF.
  test::write_text(dir / "a.txt", "# comment\n240 180\n0.5 1 2 0\r\n\n0.5 3 4 1\n0.75 239 179 0\n");
  const auto e = read_events(dir / "a.txt");
  EXPECT_EQ(e.width, 240);
  EXPECT_EQ(e.height, 180);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e.p[0], -1);
  EXPECT_EQ(e.p[1], 1);
  EXPECT_EQ(e.x[2], 239);
  test::write_text(dir / "b.txt", "0.1 1 2 -1\n0.2 1 2 +1\n");
  const auto b = read_events(dir / "b.txt");
  EXPECT_EQ(b.width, 0);
  EXPECT_EQ(b.p[0], -1);
  EXPECT_EQ(b.p[1], 1);
  test::write_text(dir / "empty.txt", "# nothing\n");
  EXPECT_EQ(read_events(dir / "empty.txt").size(), 0u);
}

TEST(Events, TxtErrorsNameLineAndEvent) {
  ScratchDir dir;
  auto check = [&](const std::string& text, std::initializer_list<std::string> frags) {
    test::write_text(dir / "e.txt", text);
    test::expect_error([&] { read_events(dir / "e.txt"); }, frags);
  };
  check("0.1 1 1 1\n0.3 1 1 1\n0.2 1 1 1\n", {"e.txt:3:", "event 2", "time-sorted"});
  check("0.1 1 1 2\n", {"e.txt:1:", "polarity"});
  check("0.1 1 1\n", {"e.txt:1:", "'t x y p'"});
  check("nan 1 1 1\n", {"e.txt:1:", "time"});
  check("0.1 -1 1 1\n", {"e.txt:1:", "x"});
  check("10 10\n0.1 10 3 1\n", {"e.txt", "event 0", "x = 10", "width 10"});
  check("10 10\n0.1 3 12 1\n", {"event 0", "y = 12"});
  test::expect_error([&] { read_events(dir / "e.csv"); }, {"e.csv", ".txt or .h5"});
  test::expect_error([&] { read_events(dir / "none.txt"); }, {"none.txt", "not found"});
}

// Writes a DSEC-style file by hand: uint32 t with t_offset, int8 polarity, given sizes.
void write_dsec(const fs::path& path, const std::vector<std::uint32_t>& t, std::int64_t t_offset,
                const std::vector<std::uint16_t>& x, const std::vector<std::uint16_t>& y,
                const std::vector<std::int8_t>& p, int width) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  auto put = [&](hid_t loc, const char* name, hid_t ft, hid_t mt, const void* data, hsize_t n) {
    hid_t s = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(loc, name, ft, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (n) H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(s);
  };
  put(g, "t", H5T_STD_U32LE, H5T_NATIVE_UINT32, t.data(), t.size());
  put(g, "x", H5T_STD_U16LE, H5T_NATIVE_UINT16, x.data(), x.size());
  put(g, "y", H5T_STD_U16LE, H5T_NATIVE_UINT16, y.data(), y.size());
  put(g, "p", H5T_STD_I8LE, H5T_NATIVE_INT8, p.data(), p.size());
  hid_t s = H5Screate(H5S_SCALAR);
  hid_t d = H5Dcreate2(f, "t_offset", H5T_STD_I64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset);
  H5Dclose(d);
  if (width > 0) {
    hid_t a = H5Acreate2(g, "width", H5T_STD_I32LE, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT, &width);
    H5Aclose(a);
  }
  H5Sclose(s);
  H5Gclose(g);
  H5Fclose(f);
}

TEST(Events, H5DsecVariant) {
  ScratchDir dir;
  write_dsec(dir / "d.h5", {0, 10, 2000000}, 5000000, {1, 2, 3}, {4, 5, 6}, {0, 1, 0}, 640);
  const auto e = read_events(dir / "d.h5");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e.width, 640);
  EXPECT_EQ(e.height, 0);
  EXPECT_DOUBLE_EQ(e.t[0], 5.0);
  EXPECT_DOUBLE_EQ(e.t[1], 5.00001);
  EXPECT_DOUBLE_EQ(e.t[2], 7.0);
  EXPECT_EQ(e.p, (std::vector<std::int8_t>{-1, 1, -1}));
}

TEST(Events, H5Errors) {
  ScratchDir dir;
  write_dsec(dir / "unsorted.h5", {0, 10, 5}, 0, {1, 2, 3}, {4, 5, 6}, {0, 1, 0}, 0);
  test::expect_error([&] { read_events(dir / "unsorted.h5"); }, {"unsorted.h5", "event 2", "time-sorted"});
  write_dsec(dir / "bounds.h5", {0, 10, 20}, 0, {1, 2, 30}, {4, 5, 6}, {0, 1, 0}, 16);
  test::expect_error([&] { read_events(dir / "bounds.h5"); }, {"bounds.h5", "event 2", "x = 30"});
  write_dsec(dir / "pol.h5", {0, 10, 20}, 0, {1, 2, 3}, {4, 5, 6}, {0, 5, 0}, 0);
  test::expect_error([&] { read_events(dir / "pol.h5"); }, {"pol.h5", "event 1", "polarity 5"});
  write_dsec(dir / "len.h5", {0, 10, 20}, 0, {1, 2}, {4, 5, 6}, {0, 1, 0}, 0);
  test::expect_error([&] { read_events(dir / "len.h5"); }, {"len.h5", "differ in length"});
  test::write_text(dir / "fake.h5", "not hdf5 at all");
  test::expect_error([&] { read_events(dir / "fake.h5"); }, {"fake.h5", "not an HDF5 file"});
  write_events_h5(dir / "good.h5", make_events());
  const std::string bytes = test::read_text(dir / "good.h5");
  test::write_text(dir / "trunc.h5", bytes.substr(0, bytes.size() / 2));
  test::expect_error([&] { read_events(dir / "trunc.h5"); }, {"trunc.h5"});
}

TEST(Events, ExposuresRoundTripAndErrors) {
  ScratchDir dir;
  const std::vector<Exposure> ex = {{"a.png", 0.0, 0.05}, {"b.png", 0.1, 0.1}};  // b: sharp frame
  write_exposures(dir / "exposures.txt", ex);
  const auto r = read_exposures(dir / "exposures.txt");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].name, "b.png");
  EXPECT_EQ(r[0].t_end, 0.05);
  EXPECT_EQ(r[1].t_start, r[1].t_end);
  test::write_text(dir / "bad.txt", "# x\na.png 0.2 0.1\n");
  test::expect_error([&] { read_exposures(dir / "bad.txt"); }, {"bad.txt:2:", "t_end 0.1 < t_start 0.2"});
  test::write_text(dir / "bad2.txt", "a.png 0.2\n");
  test::expect_error([&] { read_exposures(dir / "bad2.txt"); }, {"bad2.txt:1:", "NAME t_start t_end"});
  test::write_text(dir / "dup.txt", "a.png 0 1\na.png 1 2\n");
  test::expect_error([&] { read_exposures(dir / "dup.txt"); }, {"dup.txt:2:", "duplicate"});
}

}  // namespace
}  // namespace prism3d::io
