#include "cli/parse.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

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

[[noreturn]] void usage_error(const std::string& option, const std::string& expected,
                              const std::string& got) {
    throw Error(Error::Kind::Usage, option + ": expected " + expected + ", got '" + got + "'");
}

// A finite decimal number taking the whole text (no leading space, no
// trailing characters; "nan" and "inf" are refused as not finite).
bool parse_finite(const std::string& text, double& out) {
    if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])))
        return false;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        return false;
    out = v;
    return true;
}

double parse_positive_number(const std::string& option, const std::string& text, const char* unit) {
    double v = 0;
    if (!parse_finite(text, v) || !(v > 0.0))
        usage_error(option, std::string("a finite number > 0 (") + unit + ")", text);
    return v;
}

std::vector<double> parse_list(const std::string& option, const std::string& text,
                               std::size_t count, const std::string& expected) {
    std::vector<double> values;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        double v = 0;
        if (!parse_finite(text.substr(start, comma - start), v))
            usage_error(option, expected, text);
        values.push_back(v);
        if (comma == std::string::npos)
            break;
        start = comma + 1;
    }
    if (values.size() != count)
        usage_error(option, expected, text);
    return values;
}

}  // namespace fsdiff::cli
