// DemPairKernel: the AVX2 pair law (see engine/dem/dem_pair_kernel.h). Each line below mirrors a line of
// contact_force (engine/dem/dem_contact_model.h) or of DemEngine::Impl::pair_row; keep them in step.
#include "engine/dem/dem_pair_kernel.h"

#include <algorithm>
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace millsim {
namespace dem_detail {

void ContactBatch::reserve(int contacts) {
  const int want = (contacts + kLanes - 1) / kLanes * kLanes;
  if (want <= cap_) return;
  cap_ = std::max(want, 2 * cap_);
  // Fields an odd number of cache lines apart: at a multiple of 4 KiB (cap_ of 512, 1024, ...) they all fell
  // into the same L1 set, and the 64 000-ball drum (longer rows, larger batches) ran its owner pass far slower
  // (docs/benchmark.md, "The DEM: contact kernel and branches").
  stride_ = (cap_ + 7) / 8 * 8;
  if ((stride_ / 8) % 2 == 0) stride_ += 8;
  buf_.assign(std::size_t(fields_) * std::size_t(stride_) + 4, 0.0);
  const auto addr = reinterpret_cast<std::uintptr_t>(buf_.data());
  data_ = buf_.data() + ((32 - addr % 32) % 32) / sizeof(double);
}

void ContactBatch::pad(int from, int to) {
  for (int f = 0; f < fields_; ++f) {
    double* a = (*this)[f];
    for (int l = from + 1; l < to; ++l) a[l] = a[from];
  }
}

#if defined(__x86_64__)

bool pair_kernel_available() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") != 0;
}

// AVX2 only, no FMA: every product and sum is rounded on its own, as in the scalar law.
#pragma GCC push_options
#pragma GCC target("avx2,no-fma")

namespace {

using V = __m256d;

[[gnu::always_inline]] inline V add(V a, V b) { return _mm256_add_pd(a, b); }
[[gnu::always_inline]] inline V sub(V a, V b) { return _mm256_sub_pd(a, b); }
[[gnu::always_inline]] inline V mul(V a, V b) { return _mm256_mul_pd(a, b); }
[[gnu::always_inline]] inline V div(V a, V b) { return _mm256_div_pd(a, b); }
[[gnu::always_inline]] inline V neg(V a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
/// m ? a : b, lane by lane (m from a comparison).
[[gnu::always_inline]] inline V pick(V m, V a, V b) { return _mm256_blendv_pd(b, a, m); }
[[gnu::always_inline]] inline V gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
[[gnu::always_inline]] inline V lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
[[gnu::always_inline]] inline V both(V a, V b) { return _mm256_and_pd(a, b); }
/// Eigen's 3-vector dot: a0 b0 + (a1 b1 + a2 b2).
[[gnu::always_inline]] inline V dot(V ax, V ay, V az, V bx, V by, V bz) { return add(mul(ax, bx), add(mul(ay, by), mul(az, bz))); }

struct V3 {
  V x, y, z;
};
[[gnu::always_inline]] inline V load(const ContactBatch& b, int f, int l) { return _mm256_load_pd(b[f] + l); }
[[gnu::always_inline]] inline V3 load3(const ContactBatch& b, int f, int l) { return {load(b, f, l), load(b, f + 1, l), load(b, f + 2, l)}; }
[[gnu::always_inline]] inline void store(ContactBatch& b, int f, int l, V v) { _mm256_store_pd(b[f] + l, v); }
[[gnu::always_inline]] inline void store3(ContactBatch& b, int f, int l, const V3& v) {
  store(b, f, l, v.x);
  store(b, f + 1, l, v.y);
  store(b, f + 2, l, v.z);
}
[[gnu::always_inline]] inline V dot(const V3& a, const V3& b) { return dot(a.x, a.y, a.z, b.x, b.y, b.z); }
/// Eigen's a.cross(b).
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) {
  return {sub(mul(a.y, b.z), mul(a.z, b.y)), sub(mul(a.z, b.x), mul(a.x, b.z)), sub(mul(a.x, b.y), mul(a.y, b.x))};
}
[[gnu::always_inline]] inline V3 sub(const V3& a, const V3& b) { return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)}; }
[[gnu::always_inline]] inline V3 add(const V3& a, const V3& b) { return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)}; }
/// s * a (scalar first, as Eigen's s * vector).
[[gnu::always_inline]] inline V3 scale(V s, const V3& a) { return {mul(s, a.x), mul(s, a.y), mul(s, a.z)}; }
[[gnu::always_inline]] inline V3 pick(V m, const V3& a, const V3& b) { return {pick(m, a.x, b.x), pick(m, a.y, b.y), pick(m, a.z, b.z)}; }

/// What contact_force gives: the force on i, its tangential part, the rolling torque, the normal force, and
/// the advanced spring.
struct Law {
  V3 force, ft, rolling;
  V fn;
  V3 xi;
};
/// The lanes' law constants and step constants.
struct LawInput {
  V cn, fresh, kn, kt, ctcn, mu, roll, ieff;
};
struct StepConstants {
  V zero, one, half, dt, spring_dt, advancing;  // advancing: all bits where spring_dt > 0
  StepConstants(double dt_s, double spring_dt_s)
      : zero(_mm256_setzero_pd()),
        one(_mm256_set1_pd(1.0)),
        half(_mm256_set1_pd(0.5)),
        dt(_mm256_set1_pd(dt_s)),
        spring_dt(_mm256_set1_pd(spring_dt_s)),
        advancing(spring_dt_s > 0 ? _mm256_castsi256_pd(_mm256_set1_epi64x(-1)) : _mm256_setzero_pd()) {}
};

/// contact_force<false> for four contacts, line by line; kHertz: the Hertz-Mindlin law.
template <bool kHertz>
[[gnu::always_inline]] inline Law law(const StepConstants& c, LawInput in, const V3& nrm, V overlap, const V3& v_half, const V3& v_pred,
                                      const V3& w_pred, const V3& xi_old) {
  const V zero = c.zero, one = c.one, half = c.half, dt = c.dt;
  // Hertz-Mindlin: the stiffnesses at this overlap, K sqrt(delta), and the dashpot's delta^(1/4).
  if constexpr (kHertz) {
    const V g = _mm256_sqrt_pd(overlap);
    in.kn = mul(in.kn, g);
    in.kt = mul(in.kt, g);
    in.cn = mul(in.cn, _mm256_sqrt_pd(g));
  }
  const V fresh = gt(in.fresh, zero);
  // Weight of the dashpots and age of the spring on a contact's first step.
  const V vh_n = dot(v_half, nrm);
  const V approach = neg(vh_n);
  const V tau_fresh = pick(gt(mul(approach, dt), overlap), div(overlap, approach), dt);
  const V weighted = both(fresh, c.advancing);
  const V w = pick(weighted, add(half, div(tau_fresh, dt)), one);
  const V tau = pick(weighted, tau_fresh, c.spring_dt);
  // Normal: spring and dashpot, no attraction (std::max(0, f): f where 0 < f, else 0).
  const V vn = dot(v_pred, nrm);
  const V f_raw = sub(mul(in.kn, overlap), mul(mul(w, in.cn), vn));
  Law out;
  out.fn = pick(lt(zero, f_raw), f_raw, zero);
  const V fn = out.fn;
  // Tangential spring: a fresh one starts at ut_half tau; an old one is turned into the tangent plane
  // keeping its length, then advanced.
  const V3 ut_half = sub(v_half, scale(vh_n, nrm));
  const V len2 = dot(xi_old, xi_old);
  const V has_len = gt(len2, zero);
  const V3 xi_proj = sub(xi_old, scale(dot(xi_old, nrm), nrm));
  const V new2 = dot(xi_proj, xi_proj);
  const V3 xi_turn = pick(has_len, xi_proj, xi_old);
  const V rescale = both(has_len, gt(new2, zero));
  const V ratio = _mm256_sqrt_pd(div(len2, pick(rescale, new2, one)));
  const V3 xi_kept = pick(rescale, scale(ratio, xi_turn), xi_turn);
  const V3 xi_step = add(xi_kept, scale(c.spring_dt, ut_half));
  V3 xi = pick(fresh, scale(tau, ut_half), xi_step);
  // Tangential force: spring and dashpot, capped by Coulomb friction (the spring reset to the cap).
  const V3 ut_pred = sub(v_pred, scale(vn, nrm));
  const V ct = mul(mul(w, in.ctcn), in.cn);
  V3 ft = sub(scale(neg(in.kt), xi), scale(ct, ut_pred));
  const V cap = mul(in.mu, fn);
  const V ft2 = dot(ft, ft);
  const V capped = gt(ft2, mul(cap, cap));
  const V has_ft = gt(ft2, zero);
  const V shrink = pick(has_ft, div(cap, _mm256_sqrt_pd(pick(has_ft, ft2, one))), zero);
  ft = pick(capped, scale(shrink, ft), ft);
  const V has_kt = gt(in.kt, zero);
  const V kt_safe = pick(has_kt, in.kt, one);
  const V3 xi_cap{pick(has_kt, div(neg(ft.x), kt_safe), zero), pick(has_kt, div(neg(ft.y), kt_safe), zero),
                  pick(has_kt, div(neg(ft.z), kt_safe), zero)};
  out.xi = pick(capped, xi_cap, xi);
  out.ft = ft;
  out.force = add(scale(fn, nrm), ft);
  // Rolling resistance against the relative rolling, limited to what stops it within a step.
  const V3 wr = sub(w_pred, scale(dot(w_pred, nrm), nrm));
  const V wr_len = _mm256_sqrt_pd(dot(wr, wr));
  const V rolls = both(both(gt(in.roll, zero), gt(fn, zero)), gt(wr_len, zero));
  const V a = div(mul(in.roll, fn), pick(rolls, wr_len, one)), lim = div(in.ieff, dt);
  const V m = pick(lt(lim, a), lim, a);  // std::min(a, lim)
  out.rolling = pick(rolls, scale(neg(m), wr), V3{zero, zero, zero});
  return out;
}

/// The pairs through law<kHertz>.
template <bool kHertz>
void pair_lanes(ContactBatch& b, int n, double dt_s, double spring_dt_s) {
  const StepConstants c(dt_s, spring_dt_s);
  for (int l = 0; l < n; l += ContactBatch::kLanes) {
    const V3 d = load3(b, kDx, l);
    // pair_row: normal, overlap, levers, relative velocities of the contact point.
    const V dist = _mm256_sqrt_pd(load(b, kD2, l));
    const V3 nrm{div(d.x, dist), div(d.y, dist), div(d.z, dist)};
    const V overlap = sub(load(b, kCut, l), dist);
    const V li = sub(load(b, kRi, l), mul(c.half, overlap)), lj = sub(load(b, kRj, l), mul(c.half, overlap));
    const V3 whi = load3(b, kWhiX, l), whj = load3(b, kWhjX, l);
    const V3 wpi = load3(b, kWpiX, l), wpj = load3(b, kWpjX, l);
    const V3 v_half = sub(load3(b, kVhX, l), cross(add(scale(li, whi), scale(lj, whj)), nrm));
    const V3 v_pred = sub(load3(b, kVpX, l), cross(add(scale(li, wpi), scale(lj, wpj)), nrm));
    const LawInput in{load(b, kCn, l), load(b, kFresh, l), load(b, kKn, l), load(b, kKt, l),
                      load(b, kCtCn, l), load(b, kMu, l), load(b, kRoll, l), load(b, kIeff, l)};
    const Law r = law<kHertz>(c, in, nrm, overlap, v_half, v_pred, sub(wpi, wpj), load3(b, kSx, l));
    // pair_row: torques on the owner and on the partner.
    const V3 nxt = cross(nrm, r.ft);
    store3(b, kFx, l, r.force);
    store3(b, kTix, l, sub(r.rolling, scale(li, nxt)));
    store3(b, kTjx, l, sub(scale(neg(lj), nxt), r.rolling));
    store3(b, kSx, l, r.xi);
    store(b, kOverlap, l, overlap);
  }
}

/// The wall contacts through law<kHertz>.
template <bool kHertz>
void wall_lanes(ContactBatch& b, int n, double dt_s, double spring_dt_s) {
  const StepConstants c(dt_s, spring_dt_s);
  for (int l = 0; l < n; l += ContactBatch::kLanes) {
    const LawInput in{load(b, kWCn, l), load(b, kWFresh, l), load(b, kWKn, l), load(b, kWKt, l),
                      load(b, kWCtCn, l), load(b, kWMu, l), load(b, kWRoll, l), load(b, kWIeff, l)};
    const Law r = law<kHertz>(c, in, load3(b, kWNx, l), load(b, kWOverlap, l), load3(b, kWVhX, l), load3(b, kWVpX, l), load3(b, kWWpX, l),
                              load3(b, kWSx, l));
    store3(b, kWFx, l, r.force);
    store3(b, kWTx, l, r.ft);
    store3(b, kWRx, l, r.rolling);
    store(b, kWFn, l, r.fn);
    store3(b, kWSx, l, r.xi);
  }
}

}  // namespace

void pair_kernel(ContactBatch& b, int n, double dt_s, double spring_dt_s, bool hertz) {
  hertz ? pair_lanes<true>(b, n, dt_s, spring_dt_s) : pair_lanes<false>(b, n, dt_s, spring_dt_s);
}

void wall_kernel(ContactBatch& b, int n, double dt_s, double spring_dt_s, bool hertz) {
  hertz ? wall_lanes<true>(b, n, dt_s, spring_dt_s) : wall_lanes<false>(b, n, dt_s, spring_dt_s);
}

#pragma GCC pop_options

#else

bool pair_kernel_available() { return false; }
void pair_kernel(ContactBatch&, int, double, double, bool) {}
void wall_kernel(ContactBatch&, int, double, double, bool) {}

#endif

}  // namespace dem_detail
}  // namespace millsim
