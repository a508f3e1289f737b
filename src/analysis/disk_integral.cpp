#include "analysis/disk_integral.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace fsdiff::analysis {

namespace {

constexpr int kInitialRadii = 16, kInitialAngles = 32;
constexpr std::size_t kBudget = 1000000;  // evaluations
constexpr double kRelativeTolerance = 1e-3;
constexpr std::size_t kBatch = 256;              // cells split per round (in parallel)
constexpr std::size_t kEvaluationsPerCell = 45;  // 9 for the cell, 4 x 9 for its quarters

struct Cell {
    double u0, u1, t0, t1;
    double value, error;
};

struct Integrand {
    const diffraction::Lobe& lobe;
    double r0;
    // g_xi d^2xi in (u, theta): d^2xi = r dr dtheta, dr = r0 cosh(u) du.
    double operator()(double u, double theta) const {
        const double r = r0 * std::sinh(u);
        return lobe.eval({r * std::cos(theta), r * std::sin(theta)}) * r * r0 * std::cosh(u);
    }
};

// 3-point Gauss-Legendre in each direction (exact for degree 5 per axis).
double gauss3(const Integrand& f, double u0, double u1, double t0, double t1) {
    static constexpr double kNode[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static constexpr double kWeight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double uc = 0.5 * (u0 + u1), uh = 0.5 * (u1 - u0);
    const double tc = 0.5 * (t0 + t1), th = 0.5 * (t1 - t0);
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            sum += kWeight[i] * kWeight[j] * f(uc + uh * kNode[i], tc + th * kNode[j]);
    return sum * uh * th;
}

Cell make_cell(const Integrand& f, double u0, double u1, double t0, double t1) {
    const double um = 0.5 * (u0 + u1), tm = 0.5 * (t0 + t1);
    const double coarse = gauss3(f, u0, u1, t0, t1);
    const double fine = gauss3(f, u0, um, t0, tm) + gauss3(f, um, u1, t0, tm) +
                        gauss3(f, u0, um, tm, t1) + gauss3(f, um, u1, tm, t1);
    return {u0, u1, t0, t1, fine, std::abs(fine - coarse)};
}

}  // namespace

DiskIntegral integrate_over_disk(const diffraction::Lobe& lobe) {
    DiskIntegral out;
    if (lobe.empty())
        return out;
    const diffraction::Aperture& a = lobe.aperture();
    const Integrand f{lobe, 1.0 / (a.k * a.sigma)};
    const double u_max = std::asinh(a.k * a.sigma);  // r(u_max) = 1

    std::vector<Cell> cells(static_cast<std::size_t>(kInitialRadii) * kInitialAngles);
    tbb::parallel_for(0, kInitialRadii, [&](int i) {
        for (int j = 0; j < kInitialAngles; ++j)
            cells[static_cast<std::size_t>(i) * kInitialAngles + j] =
                make_cell(f, u_max * i / kInitialRadii, u_max * (i + 1) / kInitialRadii,
                          kTwoPiD * j / kInitialAngles, kTwoPiD * (j + 1) / kInitialAngles);
    });
    out.evaluations = cells.size() * kEvaluationsPerCell;

    // Sums in cell order after every parallel step: the result does not
    // depend on the number of threads.
    while (true) {
        out.value = out.error_estimate = 0.0;
        for (const Cell& c : cells) {
            out.value += c.value;
            out.error_estimate += c.error;
        }
        if (out.error_estimate <= kRelativeTolerance * std::abs(out.value) ||
            out.evaluations >= kBudget)
            break;
        // The worst cells (ties by position, for determinism) are split in four.
        const std::size_t k = std::min(kBatch, cells.size());
        std::vector<std::size_t> order(cells.size());
        std::iota(order.begin(), order.end(), 0);
        std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k),
                          order.end(), [&](std::size_t x, std::size_t y) {
                              return cells[x].error > cells[y].error ||
                                     (cells[x].error == cells[y].error && x < y);
                          });
        std::vector<bool> split(cells.size(), false);
        for (std::size_t i = 0; i < k; ++i)
            split[order[i]] = true;
        std::vector<Cell> children(4 * k);
        tbb::parallel_for(std::size_t(0), k, [&](std::size_t i) {
            const Cell& c = cells[order[i]];
            const double um = 0.5 * (c.u0 + c.u1), tm = 0.5 * (c.t0 + c.t1);
            children[4 * i + 0] = make_cell(f, c.u0, um, c.t0, tm);
            children[4 * i + 1] = make_cell(f, um, c.u1, c.t0, tm);
            children[4 * i + 2] = make_cell(f, c.u0, um, tm, c.t1);
            children[4 * i + 3] = make_cell(f, um, c.u1, tm, c.t1);
        });
        std::vector<Cell> next;
        next.reserve(cells.size() + 3 * k);
        for (std::size_t i = 0; i < cells.size(); ++i)
            if (!split[i])
                next.push_back(cells[i]);
        next.insert(next.end(), children.begin(), children.end());
        cells = std::move(next);
        out.evaluations += children.size() * kEvaluationsPerCell;
    }
    out.cells = cells.size();
    return out;
}

}  // namespace fsdiff::analysis
