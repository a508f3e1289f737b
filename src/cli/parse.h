// Parsing of option values that CLI11 has no built-in type for. Every
// error is fsdiff::Error (Usage): "OPTION: expected EXPECTED, got 'TEXT'".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fsdiff/preview.h"

namespace fsdiff::cli {

[[noreturn]] void usage_error(const std::string& option, const std::string& expected,
                              const std::string& got);

/// "640x480" -> {640, 480}, each in [1, kMaxResolution].
std::pair<int, int> parse_resolution(const std::string& option, const std::string& text);
/// An integer in [lo, hi] written in at most `max_digits` decimal digits
/// (no sign, exponent or saturation).
std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t lo,
                          std::uint64_t hi, std::size_t max_digits = 19);
/// Any 64-bit seed: parse_count over [0, 2^64 - 1].
std::uint64_t parse_seed(const std::string& option, const std::string& text);

/// A finite decimal number taking the whole text (no leading space, no
/// trailing characters; "nan" and "inf" are refused as not finite).
bool parse_finite(const std::string& text, double& out);
/// A finite number > 0; `unit` names its unit in the error message.
double parse_positive_number(const std::string& option, const std::string& text, const char* unit);
/// Exactly `count` comma-separated finite numbers.
std::vector<double> parse_list(const std::string& option, const std::string& text,
                               std::size_t count, const std::string& expected);
/// "X,Y,Z": three finite numbers.
std::array<double, 3> parse_vec3(const std::string& option, const std::string& text);
/// "LO,HI" in dB with LO < HI.
DbRange parse_db_range(const std::string& option, const std::string& text);

/// The wavelength (m) of --wavelength M or --frequency HZ (lambda = c / f),
/// never both, within the bounds of fsdiff/units.h; none when neither is
/// given, which is an error when `required`.
std::optional<double> parse_wave(const std::optional<std::string>& wavelength,
                                 const std::optional<std::string>& frequency, bool required);

}  // namespace fsdiff::cli
