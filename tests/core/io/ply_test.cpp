// 3DGS PLY: round trip, layout conversion (channel-major f_rest), variants and corrupt files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/io/ply.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

render::Gaussians make_gaussians(size_t n) {
  render::Gaussians g;
  g.resize(n);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) g.means[i * 3 + k] = 0.5f * i + k;
    for (int k = 0; k < 4; ++k) g.quats[i * 4 + k] = 0.1f * (k + 1) + i;
    for (int k = 0; k < 3; ++k) g.log_scales[i * 3 + k] = -2.0f + 0.25f * k;
    g.opacity_logits[i] = 0.3f * i - 1.0f;
    for (int k = 0; k < 3; ++k) g.sh0[i * 3 + k] = 0.01f * (k + 7 * i);
    for (int k = 0; k < render::kShRestCoeffs * 3; ++k) g.sh_rest[i * 45 + k] = 0.001f * k + i;
  }
  return g;
}

TEST(Ply, BinaryRoundTripIsExactAndHasStandardLayout) {
  ScratchDir dir;
  const auto g = make_gaussians(5);
  write_gaussian_ply(dir / "p.ply", g);
  const std::string bytes = test::read_text(dir / "p.ply");
  const size_t body = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - body, 5u * 62 * 4);
  // f_rest is channel-major in the file: f_rest_{c*15 + k-1} holds coefficient k of channel c.
  float rec[62];
  std::memcpy(rec, bytes.data() + body + 62 * 4, sizeof(rec));  // vertex 1
  EXPECT_EQ(rec[9 + 0 * 15 + 2], g.sh_rest[(1 * 15 + 2) * 3 + 0]);
  EXPECT_EQ(rec[9 + 2 * 15 + 14], g.sh_rest[(1 * 15 + 14) * 3 + 2]);
  EXPECT_EQ(rec[9 + 1 * 15 + 0], g.sh_rest[(1 * 15 + 0) * 3 + 1]);
  EXPECT_EQ(rec[3], 0.0f);  // normals
  EXPECT_EQ(rec[54], g.opacity_logits[1]);

  const auto r = read_gaussian_ply(dir / "p.ply");
  EXPECT_EQ(r.sh_degree, 3);
  EXPECT_EQ(r.gaussians.means, g.means);
  EXPECT_EQ(r.gaussians.quats, g.quats);
  EXPECT_EQ(r.gaussians.log_scales, g.log_scales);
  EXPECT_EQ(r.gaussians.opacity_logits, g.opacity_logits);
  EXPECT_EQ(r.gaussians.sh0, g.sh0);
  EXPECT_EQ(r.gaussians.sh_rest, g.sh_rest);
}

TEST(Ply, EmptyCloud) {
  ScratchDir dir;
  write_gaussian_ply(dir / "e.ply", render::Gaussians{});
  EXPECT_EQ(read_gaussian_ply(dir / "e.ply").gaussians.size(), 0u);
}

std::string header(const std::string& format, size_t n, int rest, bool normals, const std::string& extra = "") {
  std::string h = "ply\nformat " + format + " 1.0\ncomment test\nelement vertex " + std::to_string(n) + "\n";
  std::vector<std::string> names = {"x", "y", "z"};
  if (normals) names.insert(names.end(), {"nx", "ny", "nz"});
  names.insert(names.end(), {"f_dc_0", "f_dc_1", "f_dc_2"});
  for (int k = 0; k < rest; ++k) names.push_back("f_rest_" + std::to_string(k));
  names.insert(names.end(), {"opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"});
  for (const auto& s : names) h += "property float " + s + "\n";
  return h + extra + "end_header\n";
}

TEST(Ply, AsciiDegreeOneWithoutNormals) {
  ScratchDir dir;
  // 3 + 3 + 9 + 1 + 3 + 4 = 23 values; f_rest_{c*3 + k-1}.
  std::string s = header("ascii", 2, 9, false);
  for (int i = 0; i < 2; ++i) {
    s += "1 2 3  0.1 0.2 0.3 ";
    for (int c = 0; c < 3; ++c)
      for (int k = 1; k <= 3; ++k) s += std::to_string(10 * c + k + 100 * i) + " ";
    s += "-1.5 -3 -3 -3 1 0 0 0\n";
  }
  test::write_text(dir / "a.ply", s);
  const auto r = read_gaussian_ply(dir / "a.ply");
  EXPECT_EQ(r.sh_degree, 1);
  ASSERT_EQ(r.gaussians.size(), 2u);
  const auto& g = r.gaussians;
  EXPECT_FLOAT_EQ(g.sh_rest[(1 * 15 + 0) * 3 + 2], 121.0f);  // vertex 1, k=1, channel B
  EXPECT_FLOAT_EQ(g.sh_rest[(0 * 15 + 2) * 3 + 1], 13.0f);   // vertex 0, k=3, channel G
  EXPECT_FLOAT_EQ(g.sh_rest[(0 * 15 + 3) * 3 + 0], 0.0f);    // degree 2 coefficient absent
  EXPECT_FLOAT_EQ(g.opacity_logits[1], -1.5f);
  EXPECT_FLOAT_EQ(g.quats[4], 1.0f);
}

TEST(Ply, BinaryDegreeZeroWithDoubleAndExtraProperties) {
  ScratchDir dir;
  // A foreign property (uchar red) and a double x must be handled by type.
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty float f_dc_0\nproperty float f_dc_1\n"
      "property float f_dc_2\nproperty float opacity\nproperty float scale_0\nproperty float scale_1\n"
      "property float scale_2\nproperty float rot_0\nproperty float rot_1\nproperty float rot_2\n"
      "property float rot_3\nend_header\n";
  const double x = 1.25;
  h.append(reinterpret_cast<const char*>(&x), 8);
  const float f[2] = {2, 3};
  h.append(reinterpret_cast<const char*>(f), 8);
  h += char(200);
  for (int k = 0; k < 11; ++k) {
    const float v = 0.5f * k;
    h.append(reinterpret_cast<const char*>(&v), 4);
  }
  test::write_text(dir / "b.ply", h);
  const auto r = read_gaussian_ply(dir / "b.ply");
  EXPECT_EQ(r.sh_degree, 0);
  EXPECT_FLOAT_EQ(r.gaussians.means[0], 1.25f);
  EXPECT_FLOAT_EQ(r.gaussians.means[2], 3.0f);
  EXPECT_FLOAT_EQ(r.gaussians.sh0[2], 1.0f);
  EXPECT_FLOAT_EQ(r.gaussians.quats[3], 5.0f);
}

TEST(Ply, CorruptFilesAreRejected) {
  ScratchDir dir;
  write_gaussian_ply(dir / "good.ply", make_gaussians(3));
  const std::string good = test::read_text(dir / "good.ply");
  const size_t body = good.find("end_header\n") + 11;
  auto check = [&](const std::string& bytes, std::initializer_list<std::string> frags) {
    test::write_text(dir / "bad.ply", bytes);
    test::expect_error([&] { read_gaussian_ply(dir / "bad.ply"); }, frags);
  };
  check("plx\n" + good.substr(4), {"bad.ply", "byte offset 0", "magic"});
  check(good.substr(0, good.size() - 5), {"bad.ply", "3 vertices", "only"});
  std::string huge = good;
  huge.replace(huge.find("vertex 3"), 8, "vertex 99999999999");
  check(huge, {"99999999999 vertices"});
  std::string nan = good;
  const float q = std::nanf("");
  std::memcpy(nan.data() + body + 2 * 62 * 4 + 4, &q, 4);
  check(nan, {"vertex 2", "non-finite"});
  std::string nohdr = good.substr(0, body - 11);
  check(nohdr, {"end_header"});
  std::string missing = good;
  missing.replace(missing.find("property float opacity"), 22, "property float opacitx");
  check(missing, {"missing vertex property 'opacity'"});
  std::string big_endian = good;
  big_endian.replace(big_endian.find("binary_little_endian"), 20, "binary_big_endian");
  check(big_endian, {"binary_big_endian"});
  check(header("ascii", 1, 5, true) + "0\n", {"5 f_rest properties"});
  check(header("ascii", 2, 0, true) + "1 1 1 1\n", {"bad.ply:", "vertex 0", "expected 17 values, got 4"});
  check(header("ascii", 1, 0, true) + "1 2 3 0 0 0 1 1 1 nan 0 0 0 1 0 0 0\n", {"vertex 0", "non-finite"});
  check(header("ascii", 3, 0, true) + "1 2 3 0 0 0 1 1 1 0 0 0 0 1 0 0 0\n1 2 3 0 0 0 1 1 1 0 0 0 0 1 0 0 0\n" +
            std::string(40, ' '),
        {"expected 3 vertices, got 2"});
  test::expect_error([&] { read_gaussian_ply(dir / "none.ply"); }, {"none.ply", "not found"});
}

}  // namespace
}  // namespace prism3d::io
