// Text helpers shared by every table and message writer: a number (or a list of them) through a printf format,
// the reductions the tables take of per-joint arrays, and text made safe for one message line
// (one_line) or for JSON (valid_utf8).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace trajsim::sim {

/// `x` printed with one printf conversion, e.g. format_value("%.4f", 0.5) == "0.5000".
inline std::string format_value(const char* printf_format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, printf_format, x);
  return buf;
}

/// Each element through format_value, joined by `separator`: format_list({1, 2.5}, "%g") ==
/// "1, 2.5"; "" for none.
inline std::string format_list(const std::vector<double>& v, const char* printf_format, const char* separator = ", ") {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += separator;
    out += format_value(printf_format, v[i]);
  }
  return out;
}

/// `text` as one line: a line break, a tab or another control byte written as an escape
/// (\n, \r, \t, \xNN), so a message quoting what it read stays the one line it must be.
std::string one_line(const std::string& text);

/// `text` as valid UTF-8: each byte that does not begin a well-formed sequence (overlong
/// forms, surrogates and code points beyond U+10FFFF included) replaced by U+FFFD. A comment,
/// a robot name or a path read from a file may hold any bytes; JSON holds UTF-8 only.
std::string valid_utf8(const std::string& text);

/// The largest element, at least 0 (the tables' per-joint peaks: an empty array is 0).
inline double max_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = x > m ? x : m;
  return m;
}

/// The sum of the elements (0 for none).
inline double sum_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

}  // namespace trajsim::sim
