// Text helpers shared by every table and message writer: a number through a printf format,
// and the reductions the tables take of per-joint arrays.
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

/// `text` as one line: a line break, a tab or another control byte written as an escape
/// (\n, \r, \t, \xNN), so a message quoting what it read stays the one line it must be.
inline std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (b < 0x20 || b == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", b);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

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
