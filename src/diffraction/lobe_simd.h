// The diffracted field psi_hat(xi) = sum_j psi_hat_j(xi) of edge_wave.h,
// evaluated in single precision across edges with SIMD (Google Highway,
// runtime dispatch), for a renderer that asks for one direction at a time.
//
// Frame and units are those of edge_wave.h: the lobe frame (t, b, d) local
// to the interaction point, edge geometry in metres, xi = (omega.t, omega.b)
// dimensionless direction cosines, k = 2 pi / lambda in rad/m, the result
// dimensionless (|psi_hat|^2 per unit xi-area is a power fraction of the
// unit-power beam). field(xi) equals lobe_field(aperture, xi) (the double
// reference, sum of edge_wave) to better than 1e-6 of max |psi_hat| over a
// grid of xi (lobe_simd_test.cpp measures <= 7e-7 and requires 1e-5).
//
// Layout. The constructor copies the edges into structure-of-arrays form,
// one array per quantity, padded with zero edges to a multiple of the
// widest vector (16 floats; the kernel evaluates only the vectors that hold
// edges, so 8 edges are one AVX2 vector); per edge, in float:
//     k e_x, k e_y              (zeta' = (k e.xi', k |e| m.xi') with k |e| m = k (e_y, -e_x))
//     (k |e|)^2                 (the direct canonical radius^2 = (k |e|)^2 |xi|^2)
//     s^2 / 6, s = max(mask_length / |e|, 1)   (the mask's exponent per radius^2)
//     k |e|^2 (a - b), k |e|^2 (a + b) / 2     (re and im: the bracket's two amplitudes)
// and in double:
//     k v_x, k v_y, k z, g_x, g_y.
// A padding or zero-length edge has all of these 0: its amplitudes are 0,
// every other quantity stays finite (zeta' = 0 is caught below), so it adds
// exactly +-0.
//
// Precision. The phase k (c z - xi.v) reaches ~500 rad (k R_f at sigma =
// 25 lambda); a float phase of that size is off by up to ~3e-5 rad, three
// times the error budget of 1e-5, and more where edges cancel. The kernel
// therefore works in two passes over blocks of 256 edges:
//   1. in double lanes: the phase, reduced to [-pi, pi] (round(p / 2 pi)
//      is exact in double at these magnitudes), and the face-shifted
//      direction xi' = xi - c g; both rounded to float only afterwards.
//   2. in float lanes (twice as many): everything else, which is accurate in
//      float because it is a smooth function of quantities known to ~1e-7
//      relative.
// Double lanes were chosen over a float-float split of k v and xi because
// pass 1 is about ten double operations per edge and plainly exact enough,
// while a float-float dot product needs error-free products (an FMA each,
// or Dekker's 17-flop split on the SSE4 target, which has no FMA) and
// compensated sums: more work, more code, no gain. xi' is formed in double
// too: near a sloped face's specular direction (xi' -> 0, edge_wave.h)
// xi - c g cancels, and a float xi' would carry an absolute error of
// ~6e-8 |xi|, a relative error above 1e-5 in zeta' within |xi'| < 0.006 |xi|,
// where the masked wave is near its largest; from double it is
// relative-accurate (lobe_simd_test.cpp approaches that point to 1e-9).
//
// Numerics, as edge_wave.cpp: with m2 = min(|zeta|^2, |zeta'|^2) the masked
// product zeta_y' sqrt(1 - chi) / (2 pi |zeta'|^2) is evaluated as
// zeta_y' sqrt(-expm1(-s^2 m2 / 6)) / (2 pi |zeta'|^2), finite as zeta' -> 0
// (no 0 * inf); (cos(x/2) - sinc(x/2)) / x and sinc(x/2) use their series
// for |x/2| < 1. sin/cos are one shared polynomial evaluation after a
// three-part Cody-Waite reduction (Highway 1.0.3 has Sin and Cos, but not
// both from one reduction); expm1 is Highway's. Difference from the
// reference: |zeta'| < 1e-15 is treated as zeta' = 0 and gives 0 (in float
// |zeta'|^2 would underflow; edge_wave gives 0 only at exactly 0, and next
// to it a direction-dependent limit, masked alphas up to s / (2 pi sqrt 6),
// which no renderer sample resolves: |xi'| < 1e-15 / (k |e|)).
//
// Range: |xi| < 1. For |xi| >= 1 field() returns the same continuation as
// lobe_field (c = |xi|^2, edge_wave.h); nothing propagates there and the
// caller gives 0, as lobe_density_xi does.
//
// Dispatch: hwy/foreach_target.h compiles the kernel for every target
// Highway enables for this compiler (x86: SSSE3, SSE4, AVX2, AVX3 and the
// scalar fallback); HWY_DYNAMIC_DISPATCH picks the best one the CPU has on
// the first call. field_scalar() is a plain scalar loop of the same
// algorithm (double pass 1, float pass 2, float sums) with the standard
// library's float sin, cos and expm1, for the benchmark's comparison.
#pragma once

#include <complex>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "diffraction/edge_wave.h"

namespace fsdiff::diffraction {

/// The edges of one lobe in structure-of-arrays form; see the file comment.
/// Immutable after construction: field() may be called from many threads.
class LobeSimd {
  public:
    LobeSimd() = default;  ///< no edges: the field is 0
    /// Copies `edges` (lobe frame, edge_wave.h) for wavenumber k (rad/m).
    LobeSimd(const std::vector<EdgePiece>& edges, double k);

    /// psi_hat(xi) = sum_j edge_wave(edge_j, xi, k), SIMD over edges.
    cdouble field(glm::dvec2 xi) const;
    /// The same algorithm as a plain scalar loop (libm float functions).
    cdouble field_scalar(glm::dvec2 xi) const;

    std::size_t size() const { return count_; }  ///< edges, without padding

    /// Highway targets the kernel was compiled for (HWY_* bit values).
    static std::vector<std::int64_t> compiled_targets();
    /// Name of the target field() dispatches to now (hwy::TargetName).
    static const char* target_name();
    /// Float lanes per vector of that target.
    static std::size_t lanes();

  private:
    // Cache-line aligned storage: full-width loads never split a line.
    template <typename T>
    struct Aligned {
        using value_type = T;
        Aligned() = default;
        template <typename U>
        Aligned(const Aligned<U>&) {}
        T* allocate(std::size_t n) {
            return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64}));
        }
        void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{64}); }
        bool operator==(const Aligned&) const { return true; }
        bool operator!=(const Aligned&) const { return false; }
    };

    std::size_t count_ = 0;                   ///< edges
    std::size_t padded_ = 0;                  ///< array length, a multiple of 16
    std::vector<float, Aligned<float>> f_;    ///< float quantities, [quantity][padded_]
    std::vector<double, Aligned<double>> d_;  ///< double quantities, [quantity][padded_]
};

}  // namespace fsdiff::diffraction
