// Parsing of option values that CLI11 has no built-in type for.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace fsdiff::cli {

/// "640x480" -> {640, 480}. Throws fsdiff::Error (Usage) naming the option.
std::pair<int, int> parse_resolution(const std::string& option, const std::string& text);

/// A non-negative integer that fits in 64 bits, written in decimal digits
/// only (no sign, exponent or saturation). Throws fsdiff::Error (Usage).
std::uint64_t parse_seed(const std::string& option, const std::string& text);

}  // namespace fsdiff::cli
