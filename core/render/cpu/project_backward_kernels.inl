// Lane-parallel splat::projection_backward (docs/method.md#backward: SH colour, EWA covariance, mean,
// quaternion, log-scale, opacity and the left-perturbation pose gradient), written against the
// SIMD trait `V` of the tile kernels. Same formulas, in the same order, as the scalar template
// in splat_math.hpp, which stays the readable reference the tests hold both to. Included inside
// an anonymous namespace; needs tile_job.hpp and sh_constants.hpp.

template <class V>
void project_backward_lanes(const ProjectBackwardUniform& u, const BackwardSaved& sv, ProjectBackwardLanes& b,
                            int lane0) {
  using F = typename V::F;
  using M = typename V::M;
  auto ld = [&](const float* row) { return V::load(row + lane0); };
  auto st = [&](float* row, F v) { V::store(row + lane0, v); };
  auto c = [](double x) { return V::set1(float(x)); };
  const F zero = V::zero(), one = V::set1(1.f), two = V::set1(2.f), half = V::set1(0.5f);
  const F fx = V::set1(u.fx), fy = V::set1(u.fy);

  // Colour -> SH coefficients and the view direction d = normalize(mu - centre).
  const F dirx = V::sub(ld(b.mean[0]), V::set1(u.center[0]));
  const F diry = V::sub(ld(b.mean[1]), V::set1(u.center[1]));
  const F dirz = V::sub(ld(b.mean[2]), V::set1(u.center[2]));
  const F n = V::sqrt(V::fmadd(dirx, dirx, V::fmadd(diry, diry, V::mul(dirz, dirz))));
  const M has_dir = V::lt(zero, n);
  const F inv_n = V::div(one, V::select(has_dir, n, one));
  const F x = V::select(has_dir, V::mul(dirx, inv_n), zero);
  const F y = V::select(has_dir, V::mul(diry, inv_n), zero);
  const F z = V::select(has_dir, V::mul(dirz, inv_n), one);
  F gcol[3];
  for (int ch = 0; ch < 3; ++ch) gcol[ch] = V::mul(ld(b.sg[6 + ch]), ld(sv.positive[ch]));
  for (int ch = 0; ch < 3; ++ch) st(b.g_sh0[ch], V::mul(c(splat::kC0), gcol[ch]));
  F gdx = zero, gdy = zero, gdz = zero;
  const int n_coeffs = (u.sh_degree + 1) * (u.sh_degree + 1);
  // Y_k and dY_k/dd for k >= 1, then dL/df_k = Y_k gcol and dL/dd += (f_k . gcol) dY_k/dd.
  auto coeff = [&](int k, F yk, F ddx, F ddy, F ddz) {
    F dot = zero;
    for (int ch = 0; ch < 3; ++ch) {
      st(b.g_sh_rest[3 * (k - 1) + ch], V::mul(yk, gcol[ch]));
      dot = V::fmadd(ld(b.sh_rest[3 * (k - 1) + ch]), gcol[ch], dot);
    }
    gdx = V::fmadd(dot, ddx, gdx), gdy = V::fmadd(dot, ddy, gdy), gdz = V::fmadd(dot, ddz, gdz);
  };
  if (n_coeffs > 1) {
    const F c1 = c(splat::kC1);
    coeff(1, V::sub(zero, V::mul(c1, y)), zero, V::sub(zero, c1), zero);
    coeff(2, V::mul(c1, z), zero, zero, c1);
    coeff(3, V::sub(zero, V::mul(c1, x)), V::sub(zero, c1), zero, zero);
  }
  if (n_coeffs > 4) {
    const F xx = V::mul(x, x), yy = V::mul(y, y), zz = V::mul(z, z);
    const F xy = V::mul(x, y), yz = V::mul(y, z), xz = V::mul(x, z);
    const F k0 = c(splat::kC2[0]), k1 = c(splat::kC2[1]), k2 = c(splat::kC2[2]), k3 = c(splat::kC2[3]),
            k4 = c(splat::kC2[4]);
    coeff(4, V::mul(k0, xy), V::mul(k0, y), V::mul(k0, x), zero);
    coeff(5, V::mul(k1, yz), zero, V::mul(k1, z), V::mul(k1, y));
    coeff(6, V::mul(k2, V::sub(V::sub(V::mul(two, zz), xx), yy)), V::mul(k2, V::mul(c(-2), x)),
          V::mul(k2, V::mul(c(-2), y)), V::mul(k2, V::mul(c(4), z)));
    coeff(7, V::mul(k3, xz), V::mul(k3, z), zero, V::mul(k3, x));
    coeff(8, V::mul(k4, V::sub(xx, yy)), V::mul(k4, V::mul(two, x)), V::mul(k4, V::mul(c(-2), y)), zero);
    if (n_coeffs > 9) {
      const F m0 = c(splat::kC3[0]), m1 = c(splat::kC3[1]), m2 = c(splat::kC3[2]), m3 = c(splat::kC3[3]),
              m4 = c(splat::kC3[4]), m5 = c(splat::kC3[5]), m6 = c(splat::kC3[6]);
      const F three = c(3);
      coeff(9, V::mul(m0, V::mul(y, V::sub(V::mul(three, xx), yy))), V::mul(m0, V::mul(c(6), xy)),
            V::mul(m0, V::sub(V::mul(three, xx), V::mul(three, yy))), zero);
      coeff(10, V::mul(m1, V::mul(xy, z)), V::mul(m1, yz), V::mul(m1, xz), V::mul(m1, xy));
      const F t11 = V::sub(V::sub(V::mul(c(4), zz), xx), yy);
      coeff(11, V::mul(m2, V::mul(y, t11)), V::mul(m2, V::mul(c(-2), xy)),
            V::mul(m2, V::sub(V::sub(V::mul(c(4), zz), xx), V::mul(three, yy))), V::mul(m2, V::mul(c(8), yz)));
      coeff(12, V::mul(m3, V::mul(z, V::sub(V::sub(V::mul(two, zz), V::mul(three, xx)), V::mul(three, yy)))),
            V::mul(m3, V::mul(c(-6), xz)), V::mul(m3, V::mul(c(-6), yz)),
            V::mul(m3, V::sub(V::sub(V::mul(c(6), zz), V::mul(three, xx)), V::mul(three, yy))));
      coeff(13, V::mul(m4, V::mul(x, t11)), V::mul(m4, V::sub(V::sub(V::mul(c(4), zz), V::mul(three, xx)), yy)),
            V::mul(m4, V::mul(c(-2), xy)), V::mul(m4, V::mul(c(8), xz)));
      coeff(14, V::mul(m5, V::mul(z, V::sub(xx, yy))), V::mul(m5, V::mul(two, xz)), V::mul(m5, V::mul(c(-2), yz)),
            V::mul(m5, V::sub(xx, yy)));
      coeff(15, V::mul(m6, V::mul(x, V::sub(xx, V::mul(three, yy)))),
            V::mul(m6, V::sub(V::mul(three, xx), V::mul(three, yy))), V::mul(m6, V::mul(c(-6), xy)), zero);
    }
  }
  // Only the part of dL/dd orthogonal to d moves the direction: (g - (g.d) d) / |mu - c|.
  const F gdd = V::fmadd(gdx, x, V::fmadd(gdy, y, V::mul(gdz, z)));
  const F gdirx = V::select(has_dir, V::mul(V::fnmadd(gdd, x, gdx), inv_n), zero);
  const F gdiry = V::select(has_dir, V::mul(V::fnmadd(gdd, y, gdy), inv_n), zero);
  const F gdirz = V::select(has_dir, V::mul(V::fnmadd(gdd, z, gdz), inv_n), zero);

  // Conic -> 2-D covariance: G2 = -Q GQ Q with GQ = [[ga, gb/2], [gb/2, gc]].
  const F qa = ld(sv.conic[0]), qb = ld(sv.conic[1]), qc = ld(sv.conic[2]);
  const F sa = ld(b.sg[2]), sb = V::mul(half, ld(b.sg[3])), sc = ld(b.sg[4]);
  const F m00 = V::fmadd(qa, sa, V::mul(qb, sb)), m01 = V::fmadd(qa, sb, V::mul(qb, sc));
  const F m10 = V::fmadd(qb, sa, V::mul(qc, sb)), m11 = V::fmadd(qb, sb, V::mul(qc, sc));
  const F g00 = V::sub(zero, V::fmadd(m00, qa, V::mul(m01, qb)));
  const F g01 = V::sub(zero, V::fmadd(m00, qb, V::mul(m01, qc)));
  const F g10 = V::sub(zero, V::fmadd(m10, qa, V::mul(m11, qb)));
  const F g11 = V::sub(zero, V::fmadd(m10, qb, V::mul(m11, qc)));
  // -> camera covariance Gc = J^T G2 J (J = [[j00, 0, j02], [0, j11, j12]]) and GJ = 2 G2 J Sc.
  const F j00 = ld(sv.j00), j02 = ld(sv.j02), j11 = ld(sv.j11), j12 = ld(sv.j12);
  F H[2][3];
  H[0][0] = V::mul(g00, j00), H[0][1] = V::mul(g01, j11), H[0][2] = V::fmadd(g00, j02, V::mul(g01, j12));
  H[1][0] = V::mul(g10, j00), H[1][1] = V::mul(g11, j11), H[1][2] = V::fmadd(g10, j02, V::mul(g11, j12));
  F Gc[3][3];
  for (int k = 0; k < 3; ++k) {
    Gc[0][k] = V::mul(j00, H[0][k]);
    Gc[1][k] = V::mul(j11, H[1][k]);
    Gc[2][k] = V::fmadd(j02, H[0][k], V::mul(j12, H[1][k]));
  }
  F S[3][3];
  S[0][0] = ld(sv.cov[0]), S[0][1] = S[1][0] = ld(sv.cov[1]), S[0][2] = S[2][0] = ld(sv.cov[2]);
  S[1][1] = ld(sv.cov[3]), S[1][2] = S[2][1] = ld(sv.cov[4]), S[2][2] = ld(sv.cov[5]);
  auto GJ = [&](int i, int k) {
    return V::mul(two, V::fmadd(H[i][0], S[0][k], V::fmadd(H[i][1], S[1][k], V::mul(H[i][2], S[2][k]))));
  };
  const F GJ00 = GJ(0, 0), GJ02 = GJ(0, 2), GJ11 = GJ(1, 1), GJ12 = GJ(1, 2);

  // Camera-space mean (FoV clamp: a clamped coordinate moves tx / ty, not x / y).
  const F px = ld(sv.p[0]), py = ld(sv.p[1]), pz = ld(sv.p[2]);
  const F sm0 = ld(b.sg[0]), sm1 = ld(b.sg[1]);
  const F iz = V::div(one, pz), iz2 = V::mul(iz, iz), iz3 = V::mul(iz2, iz);
  const F tx = ld(sv.tx), ty = ld(sv.ty);
  const M cx = V::lt(zero, ld(sv.clamp_x)), cy = V::lt(zero, ld(sv.clamp_y));
  F gpx = V::mul(V::mul(fx, iz), sm0), gpy = V::mul(V::mul(fy, iz), sm1);
  F gpz = V::sub(zero, V::mul(V::fmadd(V::mul(fx, px), sm0, V::mul(V::mul(fy, py), sm1)), iz2));
  const F ex = V::mul(V::mul(fx, iz2), GJ02), ey = V::mul(V::mul(fy, iz2), GJ12);
  gpx = V::select(cx, gpx, V::sub(gpx, ex));
  gpy = V::select(cy, gpy, V::sub(gpy, ey));
  const F ctx = V::mul(V::mul(V::mul(fx, tx), iz3), GJ02), cty = V::mul(V::mul(V::mul(fy, ty), iz3), GJ12);
  gpz = V::select(cx, V::sub(gpz, ctx), gpz);
  gpz = V::select(cy, V::sub(gpz, cty), gpz);
  gpz = V::sub(gpz, V::mul(V::mul(fx, iz2), GJ00));
  gpz = V::sub(gpz, V::mul(V::mul(fy, iz2), GJ11));
  gpz = V::fmadd(two, V::add(ctx, cty), gpz);
  gpz = V::add(gpz, ld(b.sg[9]));

  // World-space mean: R^T gp + gdir.
  auto R = [&](int r, int k) { return V::set1(u.R[3 * r + k]); };
  const F gp[3] = {gpx, gpy, gpz};
  const F gdir[3] = {gdirx, gdiry, gdirz};
  for (int k = 0; k < 3; ++k)
    st(b.g_mean[k], V::fmadd(R(0, k), gp[0], V::fmadd(R(1, k), gp[1], V::fmadd(R(2, k), gp[2], gdir[k]))));

  // World covariance gradient Gw = R^T Gc R, then gM = (Gw + Gw^T) rot diag(scale).
  F T1[3][3];  // Gc R
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      T1[r][k] = V::fmadd(Gc[r][0], R(0, k), V::fmadd(Gc[r][1], R(1, k), V::mul(Gc[r][2], R(2, k))));
  F Gw[3][3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      Gw[r][k] = V::fmadd(R(0, r), T1[0][k], V::fmadd(R(1, r), T1[1][k], V::mul(R(2, r), T1[2][k])));
  F sc3[3], rot[3][3];
  for (int k = 0; k < 3; ++k) sc3[k] = ld(sv.scale[k]);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) rot[r][k] = ld(sv.rot[3 * r + k]);
  F gM[3][3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      F acc = zero;
      for (int j = 0; j < 3; ++j) acc = V::fmadd(V::add(Gw[r][j], Gw[j][r]), V::mul(rot[j][k], sc3[k]), acc);
      gM[r][k] = acc;
    }
  for (int k = 0; k < 3; ++k)
    st(b.g_log_scale[k],
       V::mul(V::fmadd(rot[0][k], gM[0][k], V::fmadd(rot[1][k], gM[1][k], V::mul(rot[2][k], gM[2][k]))), sc3[k]));
  F G[3][3];  // dL/drot = gM diag(scale)
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) G[r][k] = V::mul(gM[r][k], sc3[k]);
  F qw = ld(b.quat[0]), qx = ld(b.quat[1]), qy = ld(b.quat[2]), qz = ld(b.quat[3]);
  const F qn = V::sqrt(V::fmadd(qw, qw, V::fmadd(qx, qx, V::fmadd(qy, qy, V::mul(qz, qz)))));
  const F iqn = V::div(one, V::select(V::lt(zero, qn), qn, one));
  qw = V::mul(qw, iqn), qx = V::mul(qx, iqn), qy = V::mul(qy, iqn), qz = V::mul(qz, iqn);
  const F m2 = c(-2);
  F vq[4];
  vq[0] = V::mul(two, V::fmadd(qx, V::sub(G[2][1], G[1][2]),
                               V::fmadd(qy, V::sub(G[0][2], G[2][0]), V::mul(qz, V::sub(G[1][0], G[0][1])))));
  vq[1] = V::mul(two, V::fmadd(V::mul(m2, qx), V::add(G[1][1], G[2][2]),
                               V::fmadd(qy, V::add(G[1][0], G[0][1]),
                                        V::fmadd(qz, V::add(G[2][0], G[0][2]), V::mul(qw, V::sub(G[2][1], G[1][2]))))));
  vq[2] = V::mul(two, V::fmadd(qx, V::add(G[1][0], G[0][1]),
                               V::fmadd(V::mul(m2, qy), V::add(G[0][0], G[2][2]),
                                        V::fmadd(qz, V::add(G[2][1], G[1][2]), V::mul(qw, V::sub(G[0][2], G[2][0]))))));
  vq[3] = V::mul(
      two,
      V::fmadd(qx, V::add(G[2][0], G[0][2]),
               V::fmadd(qy, V::add(G[2][1], G[1][2]),
                        V::fmadd(V::mul(m2, qz), V::add(G[0][0], G[1][1]), V::mul(qw, V::sub(G[1][0], G[0][1]))))));
  const F qh[4] = {qw, qx, qy, qz};
  const F vdot = V::fmadd(vq[0], qh[0], V::fmadd(vq[1], qh[1], V::fmadd(vq[2], qh[2], V::mul(vq[3], qh[3]))));
  for (int k = 0; k < 4; ++k) st(b.g_quat[k], V::mul(V::fnmadd(vdot, qh[k], vq[k]), iqn));
  const F op = ld(sv.opacity);
  st(b.g_opacity, V::mul(V::mul(ld(b.sg[5]), op), V::sub(one, op)));

  // Pose: rho = gp + R gdir; phi = p x gp + vee(B - B^T), B = Gc Sc - Sc Gc. Inactive lanes
  // (garbage inputs) are masked out of the sum.
  auto X = [&](int r, int k) {
    return V::fmadd(Gc[r][0], S[0][k], V::fmadd(Gc[r][1], S[1][k], V::mul(Gc[r][2], S[2][k])));
  };
  auto Y = [&](int r, int k) {
    return V::fmadd(S[r][0], Gc[0][k], V::fmadd(S[r][1], Gc[1][k], V::mul(S[r][2], Gc[2][k])));
  };
  auto Bm = [&](int r, int k) { return V::sub(X(r, k), Y(r, k)); };
  F pose[6];
  for (int r = 0; r < 3; ++r)
    pose[r] = V::fmadd(R(r, 0), gdirx, V::fmadd(R(r, 1), gdiry, V::fmadd(R(r, 2), gdirz, gp[r])));
  pose[3] = V::add(V::fnmadd(pz, gpy, V::mul(py, gpz)), V::sub(Bm(2, 1), Bm(1, 2)));
  pose[4] = V::add(V::fnmadd(px, gpz, V::mul(pz, gpx)), V::sub(Bm(0, 2), Bm(2, 0)));
  pose[5] = V::add(V::fnmadd(py, gpx, V::mul(px, gpy)), V::sub(Bm(1, 0), Bm(0, 1)));
  const M live = V::lt(zero, ld(b.active));
  for (int k = 0; k < 6; ++k) b.pose[k] += double(V::reduce(V::select(live, pose[k], zero)));
}

template <class V>
void project_backward_block_impl(const ProjectBackwardUniform& u, const BackwardSaved& sv, ProjectBackwardLanes& b) {
  for (int k = 0; k < 6; ++k) b.pose[k] = 0;
  for (int lane0 = 0; lane0 < 16; lane0 += V::L) project_backward_lanes<V>(u, sv, b, lane0);
}
