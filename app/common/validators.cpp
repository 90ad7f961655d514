#include "app/common/validators.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

namespace fs::cli {

namespace {
std::string number_text(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}
}  // namespace

CLI::Validator number_in(double lo, double hi, bool lo_open, bool hi_open) {
    const std::string range = std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
    return CLI::Validator(
        [=](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            const bool ok = !s.empty() && *end == '\0' && std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
            return ok ? std::string() : "expected a number in " + range + ", got '" + s + "'";
        },
        range);
}

bool parse_integer_in(const std::string& s, int64_t lo, int64_t hi, int64_t& out) {
    int64_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi) return false;
    out = v;
    return true;
}

CLI::Validator integer_in(int64_t lo, int64_t hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return CLI::Validator(
        [=](std::string& s) -> std::string {
            int64_t v = 0;
            return parse_integer_in(s, lo, hi, v) ? std::string() : "expected an integer in " + range + ", got '" + s + "'";
        },
        range);
}

CLI::Validator unsigned_integer() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            uint64_t v = 0;
            const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
            const bool ok = !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
            return ok ? std::string() : "expected a non-negative integer, got '" + s + "'";
        },
        "");
}

}  // namespace fs::cli
