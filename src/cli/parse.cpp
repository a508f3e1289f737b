#include "cli/parse.h"

#include <cerrno>
#include <cstdlib>

#include "fsdiff/error.h"
#include "fsdiff/render.h"

namespace fsdiff::cli {

namespace {
bool parse_positive(const std::string& s, int max, int& out) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
        return false;
    const long v = std::strtol(s.c_str(), nullptr, 10);
    if (v < 1 || v > max)
        return false;
    out = static_cast<int>(v);
    return true;
}
}  // namespace

std::pair<int, int> parse_resolution(const std::string& option, const std::string& text) {
    constexpr int kMax = kMaxResolution;
    const auto x = text.find('x');
    int w = 0, h = 0;
    if (x == std::string::npos || !parse_positive(text.substr(0, x), kMax, w) ||
        !parse_positive(text.substr(x + 1), kMax, h))
        throw Error(Error::Kind::Usage, option + ": expected WIDTHxHEIGHT with integers in [1, " +
                                            std::to_string(kMax) + "], got '" + text + "'");
    return {w, h};
}

std::uint64_t parse_seed(const std::string& option, const std::string& text) {
    const std::string expected =
        option + ": expected an integer in [0, 18446744073709551615], got '" + text + "'";
    if (text.empty() || text.size() > 20 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        throw Error(Error::Kind::Usage, expected);
    errno = 0;
    const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE)
        throw Error(Error::Kind::Usage, expected);
    return static_cast<std::uint64_t>(v);
}

}  // namespace fsdiff::cli
