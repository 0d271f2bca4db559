// Maps instead of single percentages: the settling-time and cycle-time advantage of one
// profile over another across two swept scenario keys, from a finished sweep's sweep.csv
// (`trajsim sweep`), drawn as heatmaps by gnuplot.
//
// Per cell (x, y) with a run of profile a and one of profile b:
//   settling advantage = 1 - settle_a / settle_b   (0.5: a settles in half b's time;
//                         0 when both are settled at the end of the move; null when either
//                         never settled within the hold window, or b is settled at once and
//                         a is not, where the ratio has no meaning: drawn as holes)
//   cycle advantage    = 1 - cycle_a / cycle_b     (cycle = move + settling; null when
//                         either never settled)
// An axis value is the first number of the swept value's text (a list value such as
// [25000, 8000] is placed by its first entry).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

struct MapCell {
  double x = 0, y = 0;
  std::optional<double> settle_a, settle_b, cycle_a, cycle_b;  //!< [s]; null: not settled (or no run)
  std::optional<double> settling_advantage() const;
  std::optional<double> cycle_advantage() const;
};

struct AdvantageMap {
  std::string x_key, y_key, a, b;
  std::vector<double> xs, ys;  //!< ascending, distinct
  std::vector<MapCell> cells;  //!< xs.size() * ys.size(), x slowest: cells[i * ys.size() + j]
};

/// The map of profile a against b over x_key and y_key (columns of the sweep table).
/// Errors: a missing column, a value that is no number, no run of a or b.
Result<AdvantageMap> advantage_map(const std::string& sweep_csv, const std::string& x_key, const std::string& y_key,
                                   const std::string& a, const std::string& b);

/// map.csv: x, y, the four times and the two advantages per cell.
std::string advantage_map_csv(const AdvantageMap& m);

/// map.md: where the settling advantage lies in [lo, hi] (e.g. the folklore's 40-60%),
/// where it is larger and smaller, and where a wins the cycle, as counts and fractions
/// of the cells, plus the advantage ranges along each x.
std::string advantage_map_markdown(const AdvantageMap& m, double lo, double hi);

/// settling_advantage.png and cycle_advantage.png in dir (the band [lo, hi] in gold);
/// returns their paths. Errors: gnuplot missing or failing.
Result<std::vector<std::string>> write_advantage_plots(const AdvantageMap& m, const std::string& dir,
                                                       const std::string& title, double lo, double hi);

/// One swept key against every profile of a sweep: each profile's settling and cycle time at
/// each value of x (e.g. the payload mass), for a sweep whose only other axis is `profile`.
struct ProfileLines {
  std::string x_key;
  std::vector<double> xs;             //!< ascending, distinct
  std::vector<std::string> profiles;  //!< in the order sweep.csv first lists them
  /// [profile][x] [s]; null: not settled within the hold window, or no run
  std::vector<std::vector<std::optional<double>>> settle, cycle;
};

/// The lines of x_key from sweep.csv. Errors: a missing column, a value that is no number, a
/// profile run twice at one x (the sweep varies another key: map it with two axes).
Result<ProfileLines> profile_lines(const std::string& sweep_csv, const std::string& x_key);

/// lines.csv: x, then settle_<profile> and cycle_<profile> per profile.
std::string profile_lines_csv(const ProfileLines& l);

/// lines.md: the settling and the cycle time per x and profile (– where not settled), each
/// row's shortest cycle in bold.
std::string profile_lines_markdown(const ProfileLines& l);

/// settling_time.png and cycle_time.png in dir: a line per profile against x (gaps where not
/// settled); returns their paths. Errors: gnuplot missing or failing.
Result<std::vector<std::string>> write_profile_line_plots(const ProfileLines& l, const std::string& dir,
                                                          const std::string& title);

}  // namespace trajsim::sim
