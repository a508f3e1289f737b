// Gauss-Legendre rules for the tests' reference quadratures.
#pragma once

#include <vector>

namespace fsdiff::test {

/// The n-point rule on [0, 1]: nodes ascending, weights summing to 1; exact
/// for polynomials of degree 2n - 1.
struct GaussRule {
    std::vector<double> x;
    std::vector<double> w;
};

/// The rule of order n, 1 <= n <= 64 (built once, by Newton iteration on P_n).
const GaussRule& gauss_rule(int n);

}  // namespace fsdiff::test
