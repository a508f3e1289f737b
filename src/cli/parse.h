// Parsing of option values that CLI11 has no built-in type for.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fsdiff::cli {

/// "640x480" -> {640, 480}. Throws fsdiff::Error (Usage) naming the option.
std::pair<int, int> parse_resolution(const std::string& option, const std::string& text);

/// A non-negative integer that fits in 64 bits, written in decimal digits
/// only (no sign, exponent or saturation). Throws fsdiff::Error (Usage).
std::uint64_t parse_seed(const std::string& option, const std::string& text);

/// Throws fsdiff::Error (Usage): "OPTION: expected EXPECTED, got 'GOT'".
[[noreturn]] void usage_error(const std::string& option, const std::string& expected,
                              const std::string& got);
/// A finite decimal number taking the whole text (no leading space, no
/// trailing characters; "nan" and "inf" are refused as not finite).
bool parse_finite(const std::string& text, double& out);
/// A finite number > 0; `unit` names its unit in the error message.
double parse_positive_number(const std::string& option, const std::string& text, const char* unit);
/// Exactly `count` comma-separated finite numbers.
std::vector<double> parse_list(const std::string& option, const std::string& text,
                               std::size_t count, const std::string& expected);

}  // namespace fsdiff::cli
