#include "trajsim/scenario/samples_file.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "trajsim/io/input_file.hpp"

namespace trajsim::sim {
namespace {

// the fields of one CSV line (no quoting: names and numbers only), spaces around them trimmed
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view f = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    out.push_back(f);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

Result<SamplesFile> parse_samples_csv(std::string_view text, const std::string& source) {
  SamplesFile out;
  std::vector<std::string> header;
  std::size_t n = 0;  // joints
  int groups = 0;     // 1: q; 2: q, qd; 3: q, qd, qdd
  std::size_t line_no = 0;
  std::size_t pos = 0;
  double t0 = 0;
  auto& st = out.samples.states;
  while (pos <= text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    const std::string at = source + ":" + std::to_string(line_no) + ": ";
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    if (trimmed.empty() || trimmed == "\r" || trimmed.front() == '#') continue;
    const auto f = fields(line);
    if (header.empty()) {
      // t, then q:NAME..., then the same names as qd: and qdd:
      if (f[0] != "t") return Error{at + "column 1: '" + std::string(f[0]) + "': the first column is t (time [s])"};
      std::size_t k = 1;
      while (k < f.size() && f[k].substr(0, 2) == "q:") {
        if (f[k].size() == 2) return Error{at + "column " + std::to_string(k + 1) + ": 'q:' names no joint"};
        out.joints.emplace_back(f[k].substr(2));
        ++k;
      }
      n = out.joints.size();
      if (n == 0) return Error{at + "no position column (q:JOINT after t)"};
      groups = 1;
      for (const char* prefix : {"qd:", "qdd:"}) {
        if (k == f.size()) break;
        for (std::size_t j = 0; j < n; ++j, ++k) {
          const std::string want = prefix + out.joints[j];
          if (k >= f.size() || f[k] != want) {
            return Error{at + "column " + std::to_string(k + 1) + ": " +
                         (k < f.size() ? "'" + std::string(f[k]) + "'" : std::string("missing")) + ": expected '" +
                         want + "' (the " + (groups == 1 ? "velocity" : "acceleration") +
                         " columns name the position columns' joints in their order)"};
          }
        }
        ++groups;
      }
      if (k != f.size()) {
        return Error{at + "column " + std::to_string(k + 1) + ": '" + std::string(f[k]) +
                     "': unexpected (after t: q:JOINT columns, then optionally qd:JOINT, then qdd:JOINT)"};
      }
      header.assign(f.begin(), f.end());
      continue;
    }
    if (f.size() != header.size()) {
      return Error{at + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size())};
    }
    if (out.samples.times.size() == kMaxSamples) {
      return Error{at + "more than " + std::to_string(kMaxSamples) + " samples"};
    }
    std::vector<double> row(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto [ptr, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), row[k]);
      if (ec != std::errc() || ptr != f[k].data() + f[k].size() || f[k].empty() || !std::isfinite(row[k])) {
        return Error{at + "column " + std::to_string(k + 1) + " (" + header[k] + "): '" + std::string(f[k]) +
                     "' is not a finite number"};
      }
    }
    if (out.samples.times.empty()) {
      t0 = row[0];
    } else if (!(row[0] - t0 > out.samples.times.back())) {
      return Error{at + "column 1 (t): " + format_number(row[0]) + " s: times must increase strictly"};
    }
    out.samples.times.push_back(row[0] - t0);
    st.q.emplace_back(row.begin() + 1, row.begin() + 1 + n);
    if (groups >= 2) st.v.emplace_back(row.begin() + 1 + n, row.begin() + 1 + 2 * n);
    if (groups == 3) st.a.emplace_back(row.begin() + 1 + 2 * n, row.end());
  }
  if (header.empty()) return Error{source + ": no header (t,q:JOINT,...)"};
  if (out.samples.times.size() < 2) {
    return Error{source + ": " + std::to_string(out.samples.times.size()) + " samples; a trajectory needs at least 2"};
  }
  return out;
}

Result<SamplesFile> load_samples_file(const std::string& path) {
  auto text = read_input_file(path, kMaxTableBytes, "trajectory file");
  if (!text) return text.error();
  return parse_samples_csv(*text, path);
}

}  // namespace trajsim::sim
