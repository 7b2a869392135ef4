// The double reference rasterizer against central finite differences, on a scene built so the
// image is a smooth function of every parameter: each Gaussian reaches every pixel with
// 1/255 < alpha < 0.99, within its 3-sigma tile rectangle, and T never nears the 1e-4 stop.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/render/reference/reference_rasterizer.hpp"
#include "core/render/splat_math.hpp"
#include "tests/core/render/render_test_util.hpp"

namespace prism3d::render {
namespace {

using test::place;

struct SmoothCase {
  Gaussians g;
  Camera cam;
};

// Checks the smoothness conditions above with margins; false means "try another seed".
bool is_smooth(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  const auto c = splat::cast_camera<double>(cam);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto p = splat::project<double>(g, i, c, opt.near_plane, opt.far_plane, opt.eps2d);
    if (!p.visible) return false;
    const auto raw = splat::sh_color_raw<double>(g, i, opt.sh_degree, c.center);
    for (int ch = 0; ch < 3; ++ch)
      if (std::abs(raw[ch]) < 0.05) return false;  // away from the colour clamp kink
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const double dx = p.mean2d[0] - (x + 0.5), dy = p.mean2d[1] - (y + 0.5);
        const double s = 0.5 * (p.conic[0] * dx * dx + p.conic[2] * dy * dy) + p.conic[1] * dx * dy;
        const double a = p.opacity * std::exp(-s);
        if (s > 4.3 || a < 1.5 / 255 || a > 0.97) return false;
      }
  }
  ReferenceRasterizer ref;
  for (double a : ref.forward_double(g, cam, opt).alpha)
    if (a > 1 - 3e-4) return false;
  return true;
}

SmoothCase make_smooth_case(unsigned seed, const RenderOptions& opt) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  SmoothCase sc;
  sc.cam = test::make_camera(32, 24, 30, {0.1, -0.2, 0.05}, {0.3, -0.1, 0.5});
  const int n = 8;
  sc.g.resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = 2.5 + 1.5 * u(rng);
    double xz = 0.6 * (u(rng) - 0.5), yz = 0.5 * (u(rng) - 0.5);
    double ls = std::log(1.2 + 0.8 * u(rng));
    if (i == 0) xz = 0.8, ls = std::log(3.0);  // FoV clamp of J active in x
    place(sc.g, i, sc.cam, {xz * z, yz * z, z});
    for (int k = 0; k < 3; ++k) sc.g.log_scales[3 * i + k] = float(ls + 0.5 * (u(rng) - 0.5));
    for (int k = 0; k < 4; ++k) sc.g.quats[4 * i + k] = float(2 * u(rng) - 1);
    sc.g.opacity_logits[i] = test::logit(0.25 + 0.35 * u(rng));
    for (int k = 0; k < 3; ++k) sc.g.sh0[3 * i + k] = float(u(rng) - 0.5);
    if (i == 1) sc.g.sh0[3 * i + 2] = -3.0f;  // blue clamped to zero for this Gaussian
    for (int k = 0; k < kShRestCoeffs * 3; ++k) sc.g.sh_rest[kShRestCoeffs * 3 * i + k] = float(0.3 * (u(rng) - 0.5));
  }
  return sc;
}

double loss(const ReferenceRasterizer::ImagesD& im, const test::Upstream& w) {
  double l = 0;
  for (std::size_t i = 0; i < im.color.size(); ++i) l += im.color[i] * w.d_color[i];
  for (std::size_t i = 0; i < im.alpha.size(); ++i) l += im.alpha[i] * w.d_alpha[i] + im.depth[i] * w.d_depth[i];
  return l;
}

class ReferenceFd : public ::testing::TestWithParam<int> {};

TEST_P(ReferenceFd, AllParameterGroupsAndPose) {
  RenderOptions opt;
  opt.sh_degree = GetParam();
  opt.background = Eigen::Vector3f(0.2f, 0.5f, 0.9f);
  SmoothCase sc;
  bool found = false;
  for (unsigned seed = 1; seed < 200 && !found; ++seed) {
    sc = make_smooth_case(seed, opt);
    found = is_smooth(sc.g, sc.cam, opt);
  }
  ASSERT_TRUE(found) << "no smooth scene found";
  std::mt19937 rng(7);
  const test::Upstream up = test::random_upstream(rng, sc.cam.width, sc.cam.height);
  ReferenceRasterizer ref;
  const Render fwd = ref.forward(sc.g, sc.cam, opt);
  GaussianGrads grads;
  grads.resize(sc.g.size());
  grads.set_zero();
  const BackwardResult br = ref.backward(sc.g, sc.cam, opt, fwd, up.in(), grads);

  auto eval = [&](const Gaussians& g, const Camera& c, const RenderOptions& o) {
    return loss(ref.forward_double(g, c, o), up);
  };
  struct Group {
    const char* name;
    std::vector<float> Gaussians::*member;
  };
  const Group groups[] = {{"means", &Gaussians::means},
                          {"quats", &Gaussians::quats},
                          {"log_scales", &Gaussians::log_scales},
                          {"opacity_logits", &Gaussians::opacity_logits},
                          {"sh0", &Gaussians::sh0},
                          {"sh_rest", &Gaussians::sh_rest}};
  for (const Group& grp : groups) {
    Gaussians g = sc.g;
    std::vector<float>& v = g.*grp.member;
    std::vector<float> fd(v.size());
    for (std::size_t j = 0; j < v.size(); ++j) {
      const float orig = v[j];
      const float h = 1e-3f * std::max(1.0f, std::abs(orig));
      v[j] = orig + h;
      const double hp = double(v[j]) - orig;
      const double lp = eval(g, sc.cam, opt);
      v[j] = orig - h;
      const double hm = double(orig) - v[j];
      const double lm = eval(g, sc.cam, opt);
      v[j] = orig;
      fd[j] = float((lp - lm) / (hp + hm));
    }
    const double e = test::rel_err(grads.*grp.member, fd);
    std::printf("  degree %d %-15s rel err %.3g\n", opt.sh_degree, grp.name, e);
    EXPECT_LT(e, 2e-4) << grp.name;
  }
  {
    std::vector<float> fd(3), an(3);
    for (int k = 0; k < 3; ++k) {
      RenderOptions o = opt;
      o.background[k] = opt.background[k] + 1e-3f;
      const double lp = eval(sc.g, sc.cam, o);
      o.background[k] = opt.background[k] - 1e-3f;
      const double lm = eval(sc.g, sc.cam, o);
      fd[k] = float((lp - lm) / (double(opt.background[k] + 1e-3f) - double(opt.background[k] - 1e-3f)));
      an[k] = br.d_background[k];
    }
    const double e = test::rel_err(an, fd);
    std::printf("  degree %d %-15s rel err %.3g\n", opt.sh_degree, "background", e);
    EXPECT_LT(e, 2e-4);
  }
  {
    std::vector<float> fd(6), an(6);
    const double h = 1e-5;
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      d[k] = h;
      const double lp = eval(sc.g, test::perturb_left(sc.cam, d), opt);
      const double lm = eval(sc.g, test::perturb_left(sc.cam, -d), opt);
      fd[k] = float((lp - lm) / (2 * h));
      an[k] = float(br.d_pose[k]);
    }
    const double e = test::rel_err(an, fd);
    std::printf("  degree %d %-15s rel err %.3g  (fd rho %.4g %.4g %.4g phi %.4g %.4g %.4g)\n", opt.sh_degree, "pose",
                e, fd[0], fd[1], fd[2], fd[3], fd[4], fd[5]);
    EXPECT_LT(e, 2e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(ShDegrees, ReferenceFd, ::testing::Values(0, 1, 3));

// The covariance and SH view-direction paths of the pose gradient are not negligible here: the
// mean-only (legacy) approximation must differ from finite differences, or this test proves
// nothing about them.
TEST(ReferenceFd, PoseGradientNeedsCovarianceAndShTerms) {
  RenderOptions opt;
  opt.sh_degree = 3;
  SmoothCase sc = make_smooth_case(3, opt);
  std::mt19937 rng(9);
  const test::Upstream up = test::random_upstream(rng, sc.cam.width, sc.cam.height);
  ReferenceRasterizer ref;
  GaussianGrads grads;
  grads.resize(sc.g.size());
  grads.set_zero();
  const BackwardResult br = ref.backward(sc.g, sc.cam, opt, ref.forward(sc.g, sc.cam, opt), up.in(), grads);
  // Legacy: rho = R sum dL/dmu, phi = sum p x (R dL/dmu).
  Eigen::Matrix<double, 6, 1> legacy = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = 0; i < sc.g.size(); ++i) {
    const Eigen::Vector3d gm(grads.means[3 * i], grads.means[3 * i + 1], grads.means[3 * i + 2]);
    const Eigen::Vector3d mu(sc.g.means[3 * i], sc.g.means[3 * i + 1], sc.g.means[3 * i + 2]);
    const Eigen::Vector3d gp = sc.cam.R * gm, p = sc.cam.R * mu + sc.cam.t;
    legacy.head<3>() += gp;
    legacy.tail<3>() += p.cross(gp);
  }
  EXPECT_GT((legacy - br.d_pose).norm(), 1e-3 * br.d_pose.norm());
}

}  // namespace
}  // namespace prism3d::render
