// The SIMD kernel of lobe_simd.h. hwy/foreach_target.h compiles this file
// once per Highway target (re-including it with HWY_TARGET set to each), so
// everything outside the per-target namespace is guarded or in HWY_ONCE.
#include "diffraction/lobe_simd.h"

#include <algorithm>
#include <cmath>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "diffraction/lobe_simd.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep (re-includes this file per target)
// Both below follow foreach_target.h so that each pass sees them anew.
#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"

#ifndef FSDIFF_DIFFRACTION_LOBE_SIMD_SHARED_
#define FSDIFF_DIFFRACTION_LOBE_SIMD_SHARED_
namespace fsdiff::diffraction::lobe_simd {

// Rows of the arrays (lobe_simd.h lists what each holds).
enum FloatRow : std::size_t { kEx, kEy, kLen2, kMaskCoef, kAr, kAi, kBr, kBi, kFloatRows };
enum DoubleRow : std::size_t { kVx, kVy, kZ, kGx, kGy, kDoubleRows };

constexpr std::size_t kPad = 16;     // floats in the widest x86 vector (AVX-512)
constexpr std::size_t kBlock = 256;  // edges per round of the two passes: 3 KiB of stack scratch
static_assert(kBlock % kPad == 0, "a block holds whole vectors");

// |zeta'|^2 below this is taken as zeta' = 0 (lobe_simd.h); its square
// root is far above float underflow, so u = s^2 m2 / 6 stays normal.
constexpr float kMinRadius2 = 1e-30f;
// Largest |zeta_x'| / 2 handed to SinCos (accurate below 5e4, see there).
constexpr float kMaxHalfZetaX = 2e4f;

// sinc(y) = sum_n (-1)^n y^(2n) / (2n+1)!: through y^10, the first omitted
// term is < 2e-10 for |y| < 1. SinCos uses it for sin(r) = r sinc(r).
constexpr float kSinc[6] = {
    1.0f, -1.0f / 6.0f, 1.0f / 120.0f, -1.0f / 5040.0f, 1.0f / 362880.0f, -1.0f / 39916800.0f};
// (cos y - sinc y) / (2 y) = y sum_{n>=1} (-1)^n n y^(2n-2) / (2n+1)!, i.e.
// (cos(x/2) - sinc(x/2)) / x at x = 2y: through n = 6, relative error < 1e-10 for |y| < 1.
constexpr float kCms[6] = {-1.0f / 6.0f,     2.0f / 120.0f,       -3.0f / 5040.0f,
                           4.0f / 362880.0f, -5.0f / 39916800.0f, 6.0f / 6227020800.0f};
// cos(r) = sum_n (-1)^n r^(2n) / (2n)!, through r^10: error < 2e-10 for |r| <= pi/4.
constexpr float kCos[6] = {1.0f,           -0.5f,           1.0f / 24.0f,
                           -1.0f / 720.0f, 1.0f / 40320.0f, -1.0f / 3628800.0f};

}  // namespace fsdiff::diffraction::lobe_simd
#endif

HWY_BEFORE_NAMESPACE();
namespace fsdiff::diffraction::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using namespace lobe_simd;

static_assert(HWY_MAX_BYTES <= kPad * sizeof(float), "padding covers the widest vector");

template <class D, std::size_t N>
HWY_INLINE hn::Vec<D> Horner(D d, hn::Vec<D> x, const float (&c)[N]) {
    hn::Vec<D> acc = hn::Set(d, c[N - 1]);
    for (std::size_t i = N - 1; i-- > 0;)
        acc = hn::MulAdd(acc, x, hn::Set(d, c[i]));
    return acc;
}

// sin x and cos x from one reduction x = n pi/2 + r, |r| <= pi/4. pi/2 is
// split in three parts (9, 9 and 24 bits) so that n * part is exact for
// |n| < 2^15 even on targets without FMA: accurate for |x| < 5e4 (the
// kernel's arguments are |zeta_x'| / 2 and reduced phases in [-pi, pi]).
template <class D>
HWY_INLINE void SinCos(D d, hn::Vec<D> x, hn::Vec<D>& s, hn::Vec<D>& c) {
    const hn::RebindToSigned<D> di;
    const auto n = hn::Round(hn::Mul(x, hn::Set(d, 0.636619772f)));  // x / (pi/2)
    auto r = hn::NegMulAdd(n, hn::Set(d, 1.5703125f), x);
    r = hn::NegMulAdd(n, hn::Set(d, 4.8351287841796875e-4f), r);
    r = hn::NegMulAdd(n, hn::Set(d, 3.13916473e-7f), r);
    const auto r2 = hn::Mul(r, r);
    const auto sin_r = hn::Mul(r, Horner(d, r2, kSinc));
    const auto cos_r = Horner(d, r2, kCos);
    // Quadrant n mod 4: odd swaps sin and cos; sin changes sign for n & 2,
    // cos for (n + 1) & 2 (two's complement makes this right for n < 0).
    const auto q = hn::ConvertTo(di, n);
    const auto one = hn::Set(di, 1), two = hn::Set(di, 2);
    const auto swap = hn::RebindMask(d, hn::Eq(hn::And(q, one), one));
    const auto sin_sign = hn::BitCast(d, hn::ShiftLeft<30>(hn::And(q, two)));
    const auto cos_sign = hn::BitCast(d, hn::ShiftLeft<30>(hn::And(hn::Add(q, one), two)));
    s = hn::Xor(hn::IfThenElse(swap, cos_r, sin_r), sin_sign);
    c = hn::Xor(hn::IfThenElse(swap, sin_r, cos_r), cos_sign);
}

// Pass 1, double lanes, edges [begin, begin + n): the phase k (c z - xi.v)
// reduced to [-pi, pi], and the shifted direction xi' = xi - c g, both
// rounded to float only at the end (lobe_simd.h: why).
HWY_INLINE void PhaseAndShift(const double* HWY_RESTRICT d, std::size_t padded, std::size_t begin,
                              std::size_t n, double xi_x, double xi_y, double c,
                              float* HWY_RESTRICT phase, float* HWY_RESTRICT xs_x,
                              float* HWY_RESTRICT xs_y) {
    const hn::ScalableTag<double> dd;
    const hn::Rebind<float, decltype(dd)> df;
    const double* kvx = d + kVx * padded + begin;
    const double* kvy = d + kVy * padded + begin;
    const double* kz = d + kZ * padded + begin;
    const double* gx = d + kGx * padded + begin;
    const double* gy = d + kGy * padded + begin;
    const auto vx = hn::Set(dd, xi_x), vy = hn::Set(dd, xi_y), vc = hn::Set(dd, c);
    const auto two_pi = hn::Set(dd, kTwoPiD), inv_two_pi = hn::Set(dd, 1.0 / kTwoPiD);
    for (std::size_t i = 0; i < n; i += hn::Lanes(dd)) {
        const auto p = hn::NegMulAdd(
            vy, hn::LoadU(dd, kvy + i),
            hn::NegMulAdd(vx, hn::LoadU(dd, kvx + i), hn::Mul(vc, hn::LoadU(dd, kz + i))));
        // |p| <~ 1e3: round(p / 2 pi) * 2 pi is exact to ~1e-13 rad in double.
        const auto reduced = hn::NegMulAdd(hn::Round(hn::Mul(p, inv_two_pi)), two_pi, p);
        hn::StoreU(hn::DemoteTo(df, reduced), df, phase + i);
        hn::StoreU(hn::DemoteTo(df, hn::NegMulAdd(vc, hn::LoadU(dd, gx + i), vx)), df, xs_x + i);
        hn::StoreU(hn::DemoteTo(df, hn::NegMulAdd(vc, hn::LoadU(dd, gy + i), vy)), df, xs_y + i);
    }
}

// Pass 2, float lanes: the masked edge waves, summed into re and im.
HWY_INLINE void SumWaves(const float* HWY_RESTRICT f, std::size_t padded, std::size_t begin,
                         std::size_t n, float xi2, const float* HWY_RESTRICT phase,
                         const float* HWY_RESTRICT xs_x, const float* HWY_RESTRICT xs_y,
                         hn::Vec<hn::ScalableTag<float>>& re, hn::Vec<hn::ScalableTag<float>>& im) {
    const hn::ScalableTag<float> df;
    const float* ex = f + kEx * padded + begin;
    const float* ey = f + kEy * padded + begin;
    const float* len2 = f + kLen2 * padded + begin;
    const float* mask_coef = f + kMaskCoef * padded + begin;
    const float* ar = f + kAr * padded + begin;
    const float* ai = f + kAi * padded + begin;
    const float* br = f + kBr * padded + begin;
    const float* bi = f + kBi * padded + begin;
    const auto one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    const auto vxi2 = hn::Set(df, xi2), inv_two_pi = hn::Set(df, kInvTwoPi);
    const auto min_r2 = hn::Set(df, kMinRadius2);
    const auto max_y = hn::Set(df, kMaxHalfZetaX);
    for (std::size_t i = 0; i < n; i += hn::Lanes(df)) {
        const auto kex = hn::LoadU(df, ex + i), key = hn::LoadU(df, ey + i);
        const auto sx = hn::LoadU(df, xs_x + i), sy = hn::LoadU(df, xs_y + i);
        const auto zx = hn::MulAdd(kex, sx, hn::Mul(key, sy));  // k e.xi'
        const auto zy = hn::MulSub(key, sx, hn::Mul(kex, sy));  // k |e| m.xi'
        const auto r2 = hn::MulAdd(zx, zx, hn::Mul(zy, zy));
        // sqrt(1 - max(chi(s |zeta|), chi(s |zeta'|))) = sqrt(-expm1(-s^2 m2 / 6)).
        const auto m2 = hn::Min(hn::Mul(hn::LoadU(df, len2 + i), vxi2), r2);
        const auto u = hn::Mul(hn::LoadU(df, mask_coef + i), m2);
        const auto mask = hn::Sqrt(hn::Neg(hn::Expm1(df, hn::Neg(u))));
        // Beyond the range of SinCos (|zeta_x'| / 2 >= kMaxHalfZetaX: a face
        // nearly edge-on, |k e.(c g)| > 4e4) the wave is ~1e-9 of an edge's
        // peak (alpha ~ 1 / |zeta'|^2): such lanes are skipped, before
        // SinCos sees their argument.
        const auto valid = hn::And(hn::Ge(r2, min_r2), hn::Lt(hn::Abs(hn::Mul(half, zx)), max_y));
        // zeta_y' mask / (2 pi |zeta'|^2): finite as zeta' -> 0, 0 at zeta' = 0.
        const auto common = hn::IfThenElseZero(
            valid, hn::Mul(hn::Mul(zy, mask), hn::Div(inv_two_pi, hn::IfThenElse(valid, r2, one))));

        // (cos(x/2) - sinc(x/2)) / x and sinc(x/2) at x = zeta_x': series
        // below |x/2| = 1 (cancellation), closed form above.
        const auto y = hn::IfThenElseZero(valid, hn::Mul(half, zx));
        hn::Vec<decltype(df)> sin_y, cos_y;
        SinCos(df, y, sin_y, cos_y);
        const auto y2 = hn::Mul(y, y);
        const auto small = hn::Lt(hn::Abs(y), one);
        const auto inv_y = hn::Div(one, hn::IfThenElse(small, one, y));
        const auto sinc_closed = hn::Mul(sin_y, inv_y);
        const auto cms_closed = hn::Mul(hn::Mul(hn::Sub(cos_y, sinc_closed), inv_y), half);
        const auto sinc = hn::IfThenElse(small, Horner(df, y2, kSinc), sinc_closed);
        const auto cms = hn::IfThenElse(small, hn::Mul(y, Horner(df, y2, kCms)), cms_closed);
        const auto alpha1 = hn::Mul(common, cms), alpha2 = hn::Mul(common, sinc);

        // k |e|^2 [(a - b) alpha1 + i (a + b)/2 alpha2] (the amplitudes carry k |e|^2) ...
        const auto w_re =
            hn::MulSub(hn::LoadU(df, ar + i), alpha1, hn::Mul(hn::LoadU(df, bi + i), alpha2));
        const auto w_im =
            hn::MulAdd(hn::LoadU(df, ai + i), alpha1, hn::Mul(hn::LoadU(df, br + i), alpha2));
        // ... times exp(i phase).
        hn::Vec<decltype(df)> sin_p, cos_p;
        SinCos(df, hn::LoadU(df, phase + i), sin_p, cos_p);
        re = hn::NegMulAdd(w_im, sin_p, hn::MulAdd(w_re, cos_p, re));
        im = hn::MulAdd(w_im, cos_p, hn::MulAdd(w_re, sin_p, im));
    }
}

// `padded` is the length of each array row; only the vectors holding the
// first `count` edges are evaluated (8 edges are one AVX2 vector, not the
// 16 of the padding).
void FieldKernel(const float* HWY_RESTRICT f, const double* HWY_RESTRICT d, std::size_t padded,
                 std::size_t count, double xi_x, double xi_y, double c, double* HWY_RESTRICT out) {
    const hn::ScalableTag<float> df;
    HWY_ALIGN float phase[kBlock];
    HWY_ALIGN float xs_x[kBlock];
    HWY_ALIGN float xs_y[kBlock];
    auto re = hn::Zero(df), im = hn::Zero(df);
    const float xi2 = static_cast<float>(xi_x * xi_x + xi_y * xi_y);
    // A multiple of the float (hence of the double) lane count, <= padded.
    const std::size_t end = hwy::RoundUpTo(count, hn::Lanes(df));
    for (std::size_t begin = 0; begin < end; begin += kBlock) {
        const std::size_t n = std::min(kBlock, end - begin);
        PhaseAndShift(d, padded, begin, n, xi_x, xi_y, c, phase, xs_x, xs_y);
        SumWaves(f, padded, begin, n, xi2, phase, xs_x, xs_y, re, im);
    }
    // The lanes' partial sums (each of ~count / lanes terms) added in double.
    HWY_ALIGN float lane_re[kPad];
    HWY_ALIGN float lane_im[kPad];
    hn::Store(re, df, lane_re);
    hn::Store(im, df, lane_im);
    double sum_re = 0.0, sum_im = 0.0;
    for (std::size_t i = 0; i < hn::Lanes(df); ++i) {
        sum_re += static_cast<double>(lane_re[i]);
        sum_im += static_cast<double>(lane_im[i]);
    }
    out[0] = sum_re;
    out[1] = sum_im;
}

const char* KernelTargetName() {
    return hwy::TargetName(HWY_TARGET);
}

std::size_t KernelLanes() {
    return hn::Lanes(hn::ScalableTag<float>());
}

}  // namespace fsdiff::diffraction::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace fsdiff::diffraction {

HWY_EXPORT(FieldKernel);
HWY_EXPORT(KernelTargetName);
HWY_EXPORT(KernelLanes);

using namespace lobe_simd;

namespace {
template <std::size_t N>
float horner(float x, const float (&c)[N]) {
    float acc = c[N - 1];
    for (std::size_t i = N - 1; i-- > 0;)
        acc = acc * x + c[i];
    return acc;
}
}  // namespace

LobeSimd::LobeSimd(const std::vector<EdgePiece>& edges, double k)
    : count_(edges.size()),
      padded_((edges.size() + kPad - 1) / kPad * kPad),
      f_(kFloatRows * padded_, 0.0f),
      d_(kDoubleRows * padded_, 0.0) {
    for (std::size_t j = 0; j < count_; ++j) {
        const EdgePiece& e = edges[j];
        const double len = glm::length(e.e);
        if (!(len > 0.0))
            continue;  // edge_wave gives 0: stays a zero (padding) edge
        const double s = e.mask_length > len ? e.mask_length / len : 1.0;
        const double w = k * len * len;  // k |e|^2, m
        const cdouble amp1 = w * (e.a - e.b), amp2 = 0.5 * w * (e.a + e.b);
        auto fl = [&](FloatRow row, double value) {
            f_[row * padded_ + j] = static_cast<float>(value);
        };
        fl(kEx, k * e.e.x);
        fl(kEy, k * e.e.y);
        fl(kLen2, (k * len) * (k * len));
        fl(kMaskCoef, s * s / 6.0);
        fl(kAr, amp1.real());
        fl(kAi, amp1.imag());
        fl(kBr, amp2.real());
        fl(kBi, amp2.imag());
        d_[kVx * padded_ + j] = k * e.v.x;
        d_[kVy * padded_ + j] = k * e.v.y;
        d_[kZ * padded_ + j] = k * e.z;
        d_[kGx * padded_ + j] = e.g.x;
        d_[kGy * padded_ + j] = e.g.y;
    }
}

cdouble LobeSimd::field(glm::dvec2 xi) const {
    if (count_ == 0)
        return 0.0;
    const auto kernel = HWY_DYNAMIC_DISPATCH(FieldKernel);  // the best target the CPU runs
    double out[2];
    kernel(f_.data(), d_.data(), padded_, count_, xi.x, xi.y, depth_phase_factor(xi), out);
    return {out[0], out[1]};
}

cdouble LobeSimd::field_scalar(glm::dvec2 xi) const {
    const double c = depth_phase_factor(xi);
    const float xi2 = static_cast<float>(glm::dot(xi, xi));
    const std::size_t n = padded_;
    const float* f = f_.data();
    const double* d = d_.data();
    float re = 0.0f, im = 0.0f;
    for (std::size_t j = 0; j < count_; ++j) {
        // Pass 1 of the kernel: double.
        const double p = c * d[kZ * n + j] - (xi.x * d[kVx * n + j] + xi.y * d[kVy * n + j]);
        const float phase = static_cast<float>(p - kTwoPiD * std::nearbyint(p / kTwoPiD));
        const float sx = static_cast<float>(xi.x - c * d[kGx * n + j]);
        const float sy = static_cast<float>(xi.y - c * d[kGy * n + j]);
        // Pass 2: float.
        const float kex = f[kEx * n + j], key = f[kEy * n + j];
        const float zx = kex * sx + key * sy, zy = key * sx - kex * sy;
        const float r2 = zx * zx + zy * zy;
        if (!(r2 >= kMinRadius2) || !(std::abs(0.5f * zx) < kMaxHalfZetaX))
            continue;  // zeta' = 0, or beyond the kernel's SinCos range (as the kernel)
        const float m2 = std::min(f[kLen2 * n + j] * xi2, r2);
        const float mask = std::sqrt(-std::expm1(-f[kMaskCoef * n + j] * m2));
        const float common = zy * mask / r2 * kInvTwoPi;
        const float y = 0.5f * zx;
        float sinc, cms;
        if (std::abs(y) < 1.0f) {
            sinc = horner(y * y, kSinc);
            cms = y * horner(y * y, kCms);
        } else {
            sinc = std::sin(y) / y;
            cms = (std::cos(y) - sinc) / y * 0.5f;
        }
        const float alpha1 = common * cms, alpha2 = common * sinc;
        const float w_re = f[kAr * n + j] * alpha1 - f[kBi * n + j] * alpha2;
        const float w_im = f[kAi * n + j] * alpha1 + f[kBr * n + j] * alpha2;
        const float cos_p = std::cos(phase), sin_p = std::sin(phase);
        re += w_re * cos_p - w_im * sin_p;
        im += w_re * sin_p + w_im * cos_p;
    }
    return {static_cast<double>(re), static_cast<double>(im)};
}

std::vector<std::int64_t> LobeSimd::compiled_targets() {
    std::vector<std::int64_t> out;
    for (std::int64_t t = HWY_TARGETS; t != 0; t &= t - 1)
        out.push_back(t & -t);  // lowest set bit: one target
    return out;
}

const char* LobeSimd::target_name() {
    return HWY_DYNAMIC_DISPATCH(KernelTargetName)();
}

std::size_t LobeSimd::lanes() {
    return HWY_DYNAMIC_DISPATCH(KernelLanes)();
}

}  // namespace fsdiff::diffraction
#endif  // HWY_ONCE
