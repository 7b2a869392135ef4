// .npy arrays and the JSON value: round trips, header variants and malformed input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/io/json.hpp"
#include "core/io/npy.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

std::string npy_bytes(int major, const std::string& dict, const std::string& data) {
  std::string h = dict;
  const size_t prefix = major == 1 ? 10 : 12;
  h.append((64 - (prefix + h.size() + 1) % 64) % 64, ' ');
  h += '\n';
  std::string out = "\x93NUMPY";
  out += char(major);
  out += char(0);
  if (major == 1) {
    const std::uint16_t n = static_cast<std::uint16_t>(h.size());
    out.append(reinterpret_cast<const char*>(&n), 2);
  } else {
    const std::uint32_t n = static_cast<std::uint32_t>(h.size());
    out.append(reinterpret_cast<const char*>(&n), 4);
  }
  return out + h + data;
}

TEST(Npy, Float64RoundTrip) {
  ScratchDir dir;
  std::vector<double> d(2 * 17);
  for (size_t i = 0; i < d.size(); ++i) d[i] = std::sqrt(double(i)) - 1.0 / 3.0;
  write_npy(dir / "a.npy", {2, 17}, d);
  const NpyArray a = read_npy(dir / "a.npy");
  EXPECT_EQ(a.shape, (std::vector<size_t>{2, 17}));
  EXPECT_EQ(a.data, d);
  EXPECT_EQ(a.dtype, "<f8");
  EXPECT_DOUBLE_EQ(a.at(1, 3), d[20]);
}

TEST(Npy, Version2Float32AndIntegers) {
  ScratchDir dir;
  const float f[6] = {1.5f, -2, 3, 4, 5, 6.25f};
  test::write_text(dir / "f.npy", npy_bytes(2, "{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }",
                                            std::string(reinterpret_cast<const char*>(f), sizeof(f))));
  const NpyArray a = read_npy(dir / "f.npy");
  EXPECT_EQ(a.shape, std::vector<size_t>{6});
  EXPECT_DOUBLE_EQ(a.data[5], 6.25);
  const std::int32_t i[4] = {-7, 0, 1, 2147483647};
  test::write_text(dir / "i.npy", npy_bytes(1, "{'descr': '<i4', 'fortran_order': False, 'shape': (2, 2), }",
                                            std::string(reinterpret_cast<const char*>(i), sizeof(i))));
  const NpyArray b = read_npy(dir / "i.npy");
  EXPECT_DOUBLE_EQ(b.at(0, 0), -7);
  EXPECT_DOUBLE_EQ(b.at(1, 1), 2147483647);
  test::write_text(dir / "u.npy", npy_bytes(1, "{'descr': '|u1', 'fortran_order': False, 'shape': (), }", "\xff"));
  const NpyArray c = read_npy(dir / "u.npy");
  EXPECT_TRUE(c.shape.empty());
  EXPECT_DOUBLE_EQ(c.data[0], 255);
}

TEST(Npy, MalformedFiles) {
  ScratchDir dir;
  auto check = [&](const std::string& bytes, std::initializer_list<std::string> frags) {
    test::write_text(dir / "bad.npy", bytes);
    test::expect_error([&] { read_npy(dir / "bad.npy"); }, frags);
  };
  const std::string eight(8 * 4, '\0');
  check("\x93NUMPZ\x01\x00", {"bad.npy", "magic"});
  check(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (5,), }", eight), {"bad.npy", "5 x 8 bytes"});
  check(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999, 17), }", eight), {"needs"});
  check(npy_bytes(1, "{'descr': '>f8', 'fortran_order': False, 'shape': (4,), }", eight), {"big-endian"});
  check(npy_bytes(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (4,), }", eight), {"Fortran"});
  check(npy_bytes(1, "{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }", eight), {"not supported"});
  check(npy_bytes(1, "{'descr': '<f8', 'fortran_order': False}", eight), {"'shape'"});
  check(npy_bytes(4, "{}", ""), {"version 4"});
  std::string longhdr = npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }", eight);
  longhdr[8] = '\xff';
  longhdr[9] = '\x7f';
  check(longhdr, {"npy header"});
}

TEST(Json, ParseAndDumpRoundTrip) {
  const std::string text = R"({"scene": "x\"y\u00e9\ud83d\ude00", "iterations": 7000, "psnr": 27.125,
    "neg": -1.5e-3, "ok": true, "none": null, "list": [1, [2, {}], []], "obj": {"a": {"b": false}}})";
  const Json j = parse_json(text);
  EXPECT_EQ(j.at("scene").as_string(), "x\"y\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(j.at("iterations").as_int(), 7000);
  EXPECT_DOUBLE_EQ(j.at("neg").as_number(), -0.0015);
  EXPECT_TRUE(j.at("none").is_null());
  EXPECT_EQ(j.at("list").size(), 3u);
  EXPECT_FALSE(j.at("obj").at("a").at("b").as_bool());
  EXPECT_EQ(j.as_object().front().first, "scene");  // key order kept
  for (int indent : {-1, 0, 2}) EXPECT_EQ(parse_json(dump_json(j, indent)), j) << dump_json(j, indent);
  EXPECT_EQ(dump_json(Json(7000)), "7000");
  EXPECT_EQ(dump_json(Json(0.1)), "0.1");
  EXPECT_EQ(dump_json(Json(std::nan(""))), "null");
  EXPECT_EQ(dump_json(Json("a\nb\x01")), "\"a\\nb\\u0001\"");
}

TEST(Json, BuildAndWriteFile) {
  ScratchDir dir;
  Json m;
  m["scene"] = "cozy";
  m["deblur"]["psnr"] = 30.5;
  m["config"]["events"] = false;
  m["list"].push_back(1);
  m["list"].push_back("two");
  m["scene"] = "cozy2";  // overwrite keeps position
  write_json_file(dir / "m.json", m);
  const Json r = read_json_file(dir / "m.json");
  EXPECT_EQ(r, m);
  EXPECT_EQ(r.as_object()[0].second.as_string(), "cozy2");
  EXPECT_EQ(r.number_or("missing", -1), -1);
  EXPECT_EQ(r.at("deblur").number_or("psnr", 0), 30.5);
  EXPECT_EQ(r.string_or("scene", ""), "cozy2");
  test::expect_error([&] { r.at("nope"); }, {"missing key 'nope'"});
  test::expect_error([&] { r.at("scene").as_number(); }, {"expected a number, got a string"});
}

TEST(Json, MalformedInputNamesLineAndColumn) {
  struct Case {
    const char* text;
    const char* fragment;
  } cases[] = {
      {"", "1:1: unexpected end"},
      {"{\"a\": 1,}", "1:9: expected a string key"},
      {"{\"a\" 1}", "expected ':'"},
      {"[1 2]", "1:4: expected ',' or ']'"},
      {"{\n  \"a\": tru\n}", "2:8: invalid literal"},
      {"\"abc", "unterminated string"},
      {"\"a\tb\"", "control character"},
      {"\"\\x\"", "invalid escape"},
      {"\"\\ud800\"", "low surrogate"},
      {"01", "expected end of input"},
      {"-", "expected a digit"},
      {"1.", "after '.'"},
      {"1e", "exponent"},
      {"1e999", "out of range"},
      {"NaN", "unexpected character 'N'"},
      {"{\"a\":1,\"a\":2}", "duplicate key 'a'"},
      {"[] []", "expected end of input"},
  };
  for (const auto& c : cases) test::expect_error([&] { parse_json(c.text, "cfg.json"); }, {"cfg.json:", c.fragment});
  std::string deep(1000, '[');
  test::expect_error([&] { parse_json(deep); }, {"nesting deeper"});
}

}  // namespace
}  // namespace prism3d::io
