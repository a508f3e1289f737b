// Deterministic random numbers: PCG32 (O'Neill 2014, XSH-RR variant).
//
// Every pixel sample owns one stream, selected by hashing (seed, pixel,
// sample index), so the image does not depend on how work is split across
// threads.
#pragma once

#include <cstdint>

namespace fsdiff {

/// 64-bit finaliser (SplitMix64); used to derive stream seeds.
inline std::uint64_t mix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

class Rng {
  public:
    Rng() : Rng(0, 0) {}
    /// `sequence` selects one of 2^63 independent streams.
    Rng(std::uint64_t seed, std::uint64_t sequence) {
        state_ = 0;
        inc_ = (sequence << 1u) | 1u;
        next_u32();
        state_ += seed;
        next_u32();
    }
    /// The stream of sample `sample` of pixel `pixel` under user seed `seed`.
    static Rng for_sample(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample) {
        return Rng(mix64(seed ^ mix64(pixel)), mix64(sample ^ (seed << 1)));
    }

    std::uint32_t next_u32() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    /// Uniform float in [0, 1): 24 random mantissa bits.
    float uniform() { return static_cast<float>(next_u32() >> 8) * 0x1p-24f; }
    /// Uniform double in [0, 1) with 53 random bits.
    double uniform_double() {
        const std::uint64_t hi = next_u32() >> 5, lo = next_u32() >> 6;
        return static_cast<double>(hi * 67108864ull + lo) * 0x1p-53;
    }

  private:
    std::uint64_t state_, inc_;
};

}  // namespace fsdiff
