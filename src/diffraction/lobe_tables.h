// The lobe's sampling tables, generated at build time by
// tools/make_lobe_tables.cpp (see there for how each number is computed).
//
// Canonical coordinates zeta of one edge (edge_wave.h), dimensionless.
// f1 = (1 - chi) alpha1^2 and f2 = (1 - chi) alpha2^2 with chi = exp(-|zeta|^2 / 6):
// - kQuadrantCells{1,2}[iy * kCells + ix]: the integral of f over the cell
//   [u_ix, u_ix+1] x [u_iy, u_iy+1] of the quadrant zeta >= 0, where
//   u = asinh(zeta / kWarp) is uniform with step asinh(kExtent / kWarp) / kCells.
//   The table covers the square |zeta_x|, |zeta_y| <= kExtent and nothing beyond.
// - kSquareIntegral[t]: int f_t over that square (4 x the quadrant sum).
// - kPlaneIntegral[t]: int f_t over the whole plane (S_1, S_2 of S2.34, for
//   this mask; from tools/lobe_constants.cpp, not from the table).
// - kPlaneIntegralByScale[t][i]: the whole-plane integral of
//   (1 - chi(s |zeta|)) alpha_t^2 for s = 2^(i / 8), i = 0..kScaleSteps: the
//   constants of a piece whose mask is that of a longer edge (s = mask_length / |e|).
#pragma once

namespace fsdiff::diffraction::tables {

constexpr int kCells = 256;
constexpr int kScaleSteps = 96;

extern const double kWarp;
extern const double kExtent;
extern const double kSquareIntegral[2];
extern const double kPlaneIntegral[2];
extern const float kQuadrantCells1[kCells * kCells];
extern const float kQuadrantCells2[kCells * kCells];
extern const double kPlaneIntegralByScale[2][kScaleSteps + 1];

}  // namespace fsdiff::diffraction::tables
