// Parsing of option values that CLI11 has no built-in type for.
#pragma once

#include <string>
#include <utility>

namespace fsdiff::cli {

/// "640x480" -> {640, 480}. Throws fsdiff::Error (Usage) naming the option.
std::pair<int, int> parse_resolution(const std::string& option, const std::string& text);

}  // namespace fsdiff::cli
