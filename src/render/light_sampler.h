// Chooses one light for next-event estimation, with probability
// proportional to its power (uniform if every power is zero).
#pragma once

#include <cstddef>
#include <vector>

namespace fsdiff {

class LightSampler {
  public:
    LightSampler() = default;
    explicit LightSampler(const std::vector<float>& powers);

    bool empty() const { return pmf_.empty(); }
    /// Index of the chosen light for uniform u in [0, 1).
    std::size_t sample(float u) const;
    /// Probability of choosing light i.
    float pmf(std::size_t i) const { return pmf_[i]; }

  private:
    std::vector<float> pmf_;
    std::vector<double> cdf_;  // cdf_[i] = P(index <= i); last entry exactly 1
};

}  // namespace fsdiff
