// Lane-parallel projection + SH colour (the formulas of splat::project and splat::sh_color_raw,
// docs/method.md#projection), written once against the SIMD trait `V` of the tile kernels and instantiated
// for AVX2 and AVX-512. Included inside an anonymous namespace; needs tile_job.hpp.
//
// The records are array-of-structures, so each block is first transposed into lane arrays;
// everything after that is straight-line vector code. Culling is a lane mask: the caller keeps
// the branches that need integers (tile rectangle, binning).

// The SH constants are splat::kC0..kC3 (sh_constants.hpp), rounded to float once here.
inline float sh_c(double c) { return float(c); }

template <class V>
void project_lanes(const ProjectIn& in, std::size_t i0, int count, int lane0, ProjectLanes& o) {
  using F = typename V::F;
  using M = typename V::M;
  constexpr int L = V::L;
  alignas(64) float m[3][L], q[4][L], ls[3][L], lg[L], f0[3][L];
  for (int l = 0; l < L; ++l) {
    const int k = lane0 + l < count ? lane0 + l : 0;  // padding lanes repeat the first record
    const std::size_t i = i0 + std::size_t(k);
    for (int a = 0; a < 3; ++a) {
      m[a][l] = in.means[3 * i + a];
      ls[a][l] = in.log_scales[3 * i + a];
      f0[a][l] = in.sh0[3 * i + a];
    }
    for (int a = 0; a < 4; ++a) q[a][l] = in.quats[4 * i + a];
    lg[l] = in.opacity_logits[i];
  }
  const F zero = V::zero(), one = V::set1(1.f), two = V::set1(2.f);
  const F mx = V::load(m[0]), my = V::load(m[1]), mz = V::load(m[2]);
  auto R = [&](int r, int c) { return V::set1(in.R[3 * r + c]); };
  const F px = V::fmadd(R(0, 0), mx, V::fmadd(R(0, 1), my, V::fmadd(R(0, 2), mz, V::set1(in.t[0]))));
  const F py = V::fmadd(R(1, 0), mx, V::fmadd(R(1, 1), my, V::fmadd(R(1, 2), mz, V::set1(in.t[1]))));
  const F pz = V::fmadd(R(2, 0), mx, V::fmadd(R(2, 1), my, V::fmadd(R(2, 2), mz, V::set1(in.t[2]))));
  M valid = V::and_(V::ge(pz, V::set1(in.near_plane)), V::le(pz, V::set1(in.far_plane)));

  // Rotation of the Gaussian from its normalised quaternion, and its scales.
  F qw = V::load(q[0]), qx = V::load(q[1]), qy = V::load(q[2]), qz = V::load(q[3]);
  const F qn = V::sqrt(V::fmadd(qw, qw, V::fmadd(qx, qx, V::fmadd(qy, qy, V::mul(qz, qz)))));
  valid = V::and_(valid, V::lt(zero, qn));
  const F qinv = V::div(one, V::select(V::lt(zero, qn), qn, one));
  qw = V::mul(qw, qinv), qx = V::mul(qx, qinv), qy = V::mul(qy, qinv), qz = V::mul(qz, qinv);
  F rot[9];
  rot[0] = V::sub(one, V::mul(two, V::fmadd(qy, qy, V::mul(qz, qz))));
  rot[1] = V::mul(two, V::sub(V::mul(qx, qy), V::mul(qw, qz)));
  rot[2] = V::mul(two, V::add(V::mul(qx, qz), V::mul(qw, qy)));
  rot[3] = V::mul(two, V::add(V::mul(qx, qy), V::mul(qw, qz)));
  rot[4] = V::sub(one, V::mul(two, V::fmadd(qx, qx, V::mul(qz, qz))));
  rot[5] = V::mul(two, V::sub(V::mul(qy, qz), V::mul(qw, qx)));
  rot[6] = V::mul(two, V::sub(V::mul(qx, qz), V::mul(qw, qy)));
  rot[7] = V::mul(two, V::add(V::mul(qy, qz), V::mul(qw, qx)));
  rot[8] = V::sub(one, V::mul(two, V::fmadd(qx, qx, V::mul(qy, qy))));
  F sc[3];
  for (int a = 0; a < 3; ++a) sc[a] = V::exp_neg(V::sub(zero, V::load(ls[a])));
  // rc = R_cam rot diag(s), Sigma_c = rc rc^T.
  F rc[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      rc[3 * r + c] =
          V::mul(V::fmadd(R(r, 0), rot[c], V::fmadd(R(r, 1), rot[3 + c], V::mul(R(r, 2), rot[6 + c]))), sc[c]);
  auto dot3 = [&](int r0, int r1) {
    return V::fmadd(rc[3 * r0], rc[3 * r1],
                    V::fmadd(rc[3 * r0 + 1], rc[3 * r1 + 1], V::mul(rc[3 * r0 + 2], rc[3 * r1 + 2])));
  };
  const F cxx = dot3(0, 0), cxy = dot3(0, 1), cxz = dot3(0, 2), cyy = dot3(1, 1), cyz = dot3(1, 2), czz = dot3(2, 2);

  // Perspective Jacobian with the FoV clamp.
  const F zs = V::select(valid, pz, one);  // keeps culled lanes finite
  const F iz = V::div(one, zs);
  const F xz = V::mul(px, iz), yz = V::mul(py, iz);
  const F nxn = V::set1(-in.lim_xn), xp = V::set1(in.lim_xp), nyn = V::set1(-in.lim_yn), yp = V::set1(in.lim_yp);
  const M clx = V::and_(valid, V::or_(V::lt(xz, nxn), V::lt(xp, xz)));
  const M cly = V::and_(valid, V::or_(V::lt(yz, nyn), V::lt(yp, yz)));
  const F tx = V::mul(zs, V::min(V::max(xz, nxn), xp));
  const F ty = V::mul(zs, V::min(V::max(yz, nyn), yp));
  const F fx = V::set1(in.fx), fy = V::set1(in.fy);
  const F iz2 = V::mul(iz, iz);
  const F j00 = V::mul(fx, iz), j02 = V::sub(zero, V::mul(V::mul(fx, tx), iz2));
  const F j11 = V::mul(fy, iz), j12 = V::sub(zero, V::mul(V::mul(fy, ty), iz2));
  // jr = J rc (2 x 3), cov2d = jr jr^T + eps2d I.
  F jr0[3], jr1[3];
  for (int c = 0; c < 3; ++c) {
    jr0[c] = V::fmadd(j00, rc[c], V::mul(j02, rc[6 + c]));
    jr1[c] = V::fmadd(j11, rc[3 + c], V::mul(j12, rc[6 + c]));
  }
  const F eps = V::set1(in.eps2d);
  const F a = V::add(V::fmadd(jr0[0], jr0[0], V::fmadd(jr0[1], jr0[1], V::mul(jr0[2], jr0[2]))), eps);
  const F b = V::fmadd(jr0[0], jr1[0], V::fmadd(jr0[1], jr1[1], V::mul(jr0[2], jr1[2])));
  const F c = V::add(V::fmadd(jr1[0], jr1[0], V::fmadd(jr1[1], jr1[1], V::mul(jr1[2], jr1[2]))), eps);
  const F det = V::sub(V::mul(a, c), V::mul(b, b));
  valid = V::and_(valid, V::lt(zero, det));
  const F idet = V::div(one, V::select(V::lt(zero, det), det, one));
  const F half_tr = V::mul(V::set1(0.5f), V::add(a, c));
  const F lambda = V::add(half_tr, V::sqrt(V::max(V::set1(in.lambda_floor), V::sub(V::mul(half_tr, half_tr), det))));
  const F radius = V::ceil(V::mul(V::set1(3.f), V::sqrt(lambda)));
  const F m2x = V::fmadd(fx, xz, V::set1(in.cx)), m2y = V::fmadd(fy, yz, V::set1(in.cy));
  valid = V::and_(valid, V::lt(zero, radius));
  valid = V::and_(valid, V::and_(V::lt(zero, V::add(m2x, radius)), V::lt(V::sub(m2x, radius), V::set1(in.width))));
  valid = V::and_(valid, V::and_(V::lt(zero, V::add(m2y, radius)), V::lt(V::sub(m2y, radius), V::set1(in.height))));
  const F opacity = V::div(one, V::add(one, V::exp_neg(V::load(lg))));

  // View-dependent colour: SH up to the active degree at the unit direction from the camera.
  const F dx0 = V::sub(mx, V::set1(in.center[0])), dy0 = V::sub(my, V::set1(in.center[1]));
  const F dz0 = V::sub(mz, V::set1(in.center[2]));
  const F dn = V::sqrt(V::fmadd(dx0, dx0, V::fmadd(dy0, dy0, V::mul(dz0, dz0))));
  const M has_dir = V::lt(zero, dn);
  const F idn = V::div(one, V::select(has_dir, dn, one));
  const F x = V::select(has_dir, V::mul(dx0, idn), zero), y = V::select(has_dir, V::mul(dy0, idn), zero);
  const F z = V::select(has_dir, V::mul(dz0, idn), one);
  F col[3];
  for (int ch = 0; ch < 3; ++ch) col[ch] = V::mul(V::load(f0[ch]), V::set1(sh_c(splat::kC0)));
  const int n_coeffs = (in.sh_degree + 1) * (in.sh_degree + 1);
  if (n_coeffs > 1) {
    F basis[16];
    basis[1] = V::mul(V::set1(-sh_c(splat::kC1)), y), basis[2] = V::mul(V::set1(sh_c(splat::kC1)), z),
    basis[3] = V::mul(V::set1(-sh_c(splat::kC1)), x);
    if (in.sh_degree >= 2) {
      const F xx = V::mul(x, x), yy = V::mul(y, y), zz = V::mul(z, z);
      const F xy = V::mul(x, y), yzv = V::mul(y, z), xzv = V::mul(x, z);
      basis[4] = V::mul(V::set1(sh_c(splat::kC2[0])), xy);
      basis[5] = V::mul(V::set1(sh_c(splat::kC2[1])), yzv);
      basis[6] = V::mul(V::set1(sh_c(splat::kC2[2])), V::sub(V::sub(V::mul(two, zz), xx), yy));
      basis[7] = V::mul(V::set1(sh_c(splat::kC2[3])), xzv);
      basis[8] = V::mul(V::set1(sh_c(splat::kC2[4])), V::sub(xx, yy));
      if (in.sh_degree >= 3) {
        const F three = V::set1(3.f), four = V::set1(4.f);
        basis[9] = V::mul(V::mul(V::set1(sh_c(splat::kC3[0])), y), V::sub(V::mul(three, xx), yy));
        basis[10] = V::mul(V::mul(V::set1(sh_c(splat::kC3[1])), xy), z);
        basis[11] = V::mul(V::mul(V::set1(sh_c(splat::kC3[2])), y), V::sub(V::sub(V::mul(four, zz), xx), yy));
        basis[12] = V::mul(V::mul(V::set1(sh_c(splat::kC3[3])), z),
                           V::sub(V::sub(V::mul(two, zz), V::mul(three, xx)), V::mul(three, yy)));
        basis[13] = V::mul(V::mul(V::set1(sh_c(splat::kC3[4])), x), V::sub(V::sub(V::mul(four, zz), xx), yy));
        basis[14] = V::mul(V::mul(V::set1(sh_c(splat::kC3[5])), z), V::sub(xx, yy));
        basis[15] = V::mul(V::mul(V::set1(sh_c(splat::kC3[6])), x), V::sub(xx, V::mul(three, yy)));
      }
    }
    // Transposed whole before the vector loads: a vector load right after the scalar stores
    // that fill it stalls on store forwarding. Lanes past count repeat the first record.
    const int n_rest = 3 * (n_coeffs - 1);
    alignas(64) float shr[45][L];
    for (int l = 0; l < L; ++l) {
      const int kk = lane0 + l < count ? lane0 + l : 0;
      const float* row = in.sh_rest + (i0 + std::size_t(kk)) * 45;
      for (int k = 0; k < n_rest; ++k) shr[k][l] = row[k];
    }
    for (int k = 1; k < n_coeffs; ++k)
      for (int ch = 0; ch < 3; ++ch) col[ch] = V::fmadd(V::load(shr[3 * (k - 1) + ch]), basis[k], col[ch]);
  }
  const F half = V::set1(0.5f);

  const int off = lane0;
  V::store(o.px + off, px), V::store(o.py + off, py), V::store(o.pz + off, pz);
  for (int k = 0; k < 9; ++k) V::store(o.rot[k] + off, rot[k]);
  for (int k = 0; k < 3; ++k) V::store(o.scale[k] + off, sc[k]);
  V::store(o.cov_cam[0] + off, cxx), V::store(o.cov_cam[1] + off, cxy), V::store(o.cov_cam[2] + off, cxz);
  V::store(o.cov_cam[3] + off, cyy), V::store(o.cov_cam[4] + off, cyz), V::store(o.cov_cam[5] + off, czz);
  V::store(o.tx + off, tx), V::store(o.ty + off, ty);
  V::store(o.j00 + off, j00), V::store(o.j02 + off, j02), V::store(o.j11 + off, j11), V::store(o.j12 + off, j12);
  V::store(o.cov2d[0] + off, a), V::store(o.cov2d[1] + off, b), V::store(o.cov2d[2] + off, c);
  V::store(o.conic[0] + off, V::mul(c, idet));
  V::store(o.conic[1] + off, V::sub(zero, V::mul(b, idet)));
  V::store(o.conic[2] + off, V::mul(a, idet));
  V::store(o.radius + off, radius);
  V::store(o.mean2d[0] + off, m2x), V::store(o.mean2d[1] + off, m2y);
  V::store(o.opacity + off, opacity);
  for (int ch = 0; ch < 3; ++ch) V::store(o.color[ch] + off, V::add(col[ch], half));
  // Lanes past count repeat the first record and never count (L <= 16, count > lane0).
  const int used = count - lane0 < L ? count - lane0 : L;
  const uint32_t lanes = (1u << used) - 1u;
  o.valid |= (uint32_t(V::bits(valid)) & lanes) << lane0;
  o.clamp_x |= (uint32_t(V::bits(clx)) & lanes) << lane0;
  o.clamp_y |= (uint32_t(V::bits(cly)) & lanes) << lane0;
}

template <class V>
void project_block_impl(const ProjectIn& in, std::size_t i0, int count, ProjectLanes& out) {
  out.valid = out.clamp_x = out.clamp_y = 0;
  for (int lane0 = 0; lane0 < count; lane0 += V::L) project_lanes<V>(in, i0, count, lane0, out);
}
