#include "cli/parse.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "fsdiff/error.h"
#include "fsdiff/render.h"
#include "fsdiff/units.h"

namespace fsdiff::cli {

namespace {
// Decimal digits only (no sign, space, exponent or saturation), at most
// `digits` of them, for a value in [lo, hi].
bool parse_digits(const std::string& s, std::size_t digits, std::uint64_t lo, std::uint64_t hi,
                  std::uint64_t& out) {
    if (s.empty() || s.size() > digits || s.find_first_not_of("0123456789") != std::string::npos)
        return false;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
    out = v;
    return errno != ERANGE && v >= lo && v <= hi;
}

std::string format_g(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}
}  // namespace

[[noreturn]] void usage_error(const std::string& option, const std::string& expected,
                              const std::string& got) {
    throw Error(Error::Kind::Usage, option + ": expected " + expected + ", got '" + got + "'");
}

std::pair<int, int> parse_resolution(const std::string& option, const std::string& text) {
    constexpr int kMax = kMaxResolution;
    const auto x = text.find('x');
    std::uint64_t w = 0, h = 0;
    if (x == std::string::npos || !parse_digits(text.substr(0, x), 6, 1, kMax, w) ||
        !parse_digits(text.substr(x + 1), 6, 1, kMax, h))
        usage_error(option, "WIDTHxHEIGHT with integers in [1, " + std::to_string(kMax) + "]",
                    text);
    return {static_cast<int>(w), static_cast<int>(h)};
}

std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t lo,
                          std::uint64_t hi, std::size_t max_digits) {
    std::uint64_t v = 0;
    if (!parse_digits(text, max_digits, lo, hi, v))
        usage_error(option,
                    "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", text);
    return v;
}

std::uint64_t parse_seed(const std::string& option, const std::string& text) {
    return parse_count(option, text, 0, std::numeric_limits<std::uint64_t>::max(), 20);
}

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

std::array<double, 3> parse_vec3(const std::string& option, const std::string& text) {
    const std::vector<double> v = parse_list(option, text, 3, "three finite numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

DbRange parse_db_range(const std::string& option, const std::string& text) {
    const std::vector<double> v = parse_list(option, text, 2, "LO,HI in dB with LO < HI");
    if (!(v[0] < v[1]))
        usage_error(option, "LO,HI in dB with LO < HI", text);
    return DbRange{v[0], v[1]};
}

std::optional<double> parse_wave(const std::optional<std::string>& wavelength,
                                 const std::optional<std::string>& frequency, bool required) {
    if (wavelength && frequency)
        throw Error(Error::Kind::Usage, "--wavelength, --frequency: give one of them (got both)");
    const std::string longest = format_g("%g m", kMaxWavelength_m);
    if (wavelength) {
        const double v = parse_positive_number("--wavelength", *wavelength, "m");
        if (!wavelength_in_range(v))
            usage_error("--wavelength", "a wavelength of at most " + longest, *wavelength);
        return v;
    }
    if (frequency) {
        const double f = parse_positive_number("--frequency", *frequency, "Hz");
        if (!frequency_in_range(f))
            usage_error("--frequency",
                        "a frequency in [" + format_g("%.10g", kMinFrequency_hz) + ", " +
                            format_g("%g", kMaxFrequency_hz) + "] Hz (wavelength <= " + longest +
                            ")",
                        *frequency);
        return wavelength_of_frequency(f);
    }
    if (required)
        throw Error(Error::Kind::Usage,
                    "--wavelength, --frequency: give one of them (got neither)");
    return std::nullopt;
}

}  // namespace fsdiff::cli
