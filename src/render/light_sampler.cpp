#include "render/light_sampler.h"

#include <algorithm>
#include <cmath>

namespace fsdiff {

LightSampler::LightSampler(const std::vector<float>& powers) {
    if (powers.empty())
        return;
    // Non-finite or negative powers count as zero.
    auto usable = [](float p) {
        return std::isfinite(p) && p > 0.0f ? static_cast<double>(p) : 0.0;
    };
    double total = 0;
    for (float p : powers)
        total += usable(p);
    const std::size_t n = powers.size();
    pmf_.resize(n);
    cdf_.resize(n);
    double acc = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double p = total > 0 ? usable(powers[i]) / total : 1.0 / static_cast<double>(n);
        pmf_[i] = static_cast<float>(p);
        acc += p;
        cdf_[i] = acc;
    }
    cdf_.back() = 1.0;
}

std::size_t LightSampler::sample(float u) const {
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u));
    // The first entry with cdf > u always has a positive probability.
    return std::min(static_cast<std::size_t>(it - cdf_.begin()), cdf_.size() - 1);
}

}  // namespace fsdiff
