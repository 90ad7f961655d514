// Value checks for the command lines of both front ends (flowstyle-cli and the editor),
// declared on CLI11 options so that --help shows the range and every bad value is reported
// in one wording: "--k: expected an integer in [1, 65536], got '0'".
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>

namespace fs::cli {

// A finite number in the interval, its ends excluded where `*_open` says so.
CLI::Validator number_in(double lo, double hi, bool lo_open = false, bool hi_open = false);
// A whole number (decimal digits, a leading '-' only when lo < 0) in [lo, hi].
CLI::Validator integer_in(int64_t lo, int64_t hi);
// The same test outside an option (a part of a value, as W and H of --size): `s` whole, in
// [lo, hi]; the number lands in `out`.
bool parse_integer_in(const std::string& s, int64_t lo, int64_t hi, int64_t& out);
// Any unsigned 64-bit integer (seeds).
CLI::Validator unsigned_integer();

}  // namespace fs::cli
