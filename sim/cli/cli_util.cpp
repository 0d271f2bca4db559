#include "cli_util.hpp"

#include <malloc.h>

#include "trajsim/io/interrupted.hpp"
#include "trajsim/io/text.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace trajsim::cli {

void serve_large_blocks_from_the_heap() {
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's maximum (HEAP_MAX_SIZE / 2)
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
}

Result<std::vector<double>> parse_list(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    // trim blanks
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    const std::string s = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) {
      return Error{flag + ": '" + s + "' is not a number (in '" + text + "')"};
    }
    if (errno == ERANGE && (x == HUGE_VAL || x == -HUGE_VAL)) {
      return Error{flag + ": '" + s + "' is out of the range of a double"};
    }
    out.push_back(x);
  }
  if (out.empty() || (!text.empty() && text.back() == ',')) {
    return Error{flag + ": expected a number or a comma list of numbers, got '" + text + "'"};
  }
  return out;
}

Result<std::vector<std::vector<double>>> parse_rows(const std::string& flag, const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::stringstream ss(text);
  std::string row;
  while (std::getline(ss, row, ';')) {
    auto r = parse_list(flag, row);
    if (!r) return r.error();
    rows.push_back(std::move(r).value());
  }
  if (rows.empty()) return Error{flag + ": expected rows of numbers separated by ';'"};
  return rows;
}

int fail_or_interrupted(const std::string& command, const Error& e, const std::atomic<bool>* cancel,
                        const std::string& kept) {
  if (!sim::interrupted(cancel)) return fail(command, e);
  std::fprintf(stderr, "trajsim %s: %s; %s\n", command.c_str(), sim::kInterrupted, kept.c_str());
  return kExitInterrupted;
}

int fail(const std::string& command, const Error& e) {
  // one line, whatever the message quotes (a value read with a line break in it)
  std::fprintf(stderr, "trajsim %s: %s\n", command.c_str(), sim::one_line(e.message).c_str());
  return kExitBadInput;
}

Result<planners::Shaper> parse_shaper(const std::string& text) {
  const std::string flag = "--shaper = '" + text + "'";
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (true) {
    const auto colon = text.find(':', at);
    parts.push_back(text.substr(at, colon == std::string::npos ? std::string::npos : colon - at));
    if (colon == std::string::npos) break;
    at = colon + 1;
  }
  if (parts.size() < 2 || parts.size() > 3) {
    return Error{flag + ": expected TYPE:FREQUENCY_HZ[:DAMPING_RATIO], e.g. zvd:9.8:0.04"};
  }
  const auto type = planners::shaper_from_name(parts[0]);
  if (!type) return Error{flag + ": '" + parts[0] + "' is not a shaper (" + planners::shaper_names(", ") + ")"};
  auto number = [&](const std::string& field, const std::string& value) -> Result<double> {
    auto v = parse_list(field, value);
    if (!v) return Error{flag + ": " + v.error().message};
    if (v->size() != 1) return Error{flag + ": " + field + ": one number"};
    return (*v)[0];
  };
  auto f = number("frequency_hz", parts[1]);
  if (!f) return f.error();
  double zeta = 0;
  if (parts.size() == 3) {
    auto z = number("damping_ratio", parts[2]);
    if (!z) return z.error();
    zeta = *z;
  }
  auto d = planners::design_shaper(*type, *f, zeta);
  if (!d) return Error{flag + ": " + d.error().message};
  return d;
}

}  // namespace trajsim::cli
