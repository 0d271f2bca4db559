#include "trajsim/render/advantage_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "trajsim/io/subprocess.hpp"
#include "trajsim/io/atomic_path.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// one CSV record: fields split at commas outside double quotes, "" inside quotes is a quote
std::vector<std::string> csv_record(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// the first number in a value's text ("0.5", "[25000, 8000]")
std::optional<double> first_number(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '-' || text[i] == '+' || text[i] == '.') {
      char* end = nullptr;
      const double v = std::strtod(text.c_str() + i, &end);
      if (end != text.c_str() + i) return v;
    }
  }
  return std::nullopt;
}

std::optional<double> number_or_null(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return std::nullopt;
  return v;
}

std::string num(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", *v);
  return buf;
}

// a map this small has each cell's percentage written in it; an axis shows at most this many
// tick labels
constexpr std::size_t kMaxLabelledCells = 200;
constexpr std::size_t kMaxTicks = 12;

std::string gp_num(const std::optional<double>& v) { return v && std::isfinite(*v) ? num(v) : "NaN"; }

std::string pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * f);
  return buf;
}

// a gnuplot string literal
std::string quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

// runs the script, which writes each output's temporary, then puts the images in place
Result<std::vector<std::string>> run_gnuplot(const std::string& script, std::vector<AtomicPath>& outputs) {
  auto gp = detail::Subprocess::start({"gnuplot"});
  if (!gp) return gp.error();
  if (auto e = (*gp)->write(script)) {
    auto why = (*gp)->finish();
    return why ? *why : *e;
  }
  if (auto e = (*gp)->finish()) return *e;
  std::vector<std::string> paths;
  for (auto& out : outputs) {
    if (!fs::exists(out.temp_path())) return Error{out.final_path() + ": gnuplot wrote no image"};
    if (auto e = out.commit()) return *e;
    paths.push_back(out.final_path());
  }
  return paths;
}

// the column of `name` in a sweep.csv header: the field itself, or the field with its unit
// (`settling_time [s]`)
Result<std::size_t> column_of(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find_if(header.begin(), header.end(), [&](const std::string& field) {
    return field == name || (field.size() > name.size() + 2 && field.compare(0, name.size() + 2, name + " [") == 0 &&
                             field.back() == ']');
  });
  if (it == header.end()) return Error{"sweep.csv: no column '" + name + "'"};
  return static_cast<std::size_t>(it - header.begin());
}

// One row of a sweep table: its line number and the fields of the columns asked for.
struct SweepRow {
  int line = 0;
  std::vector<std::string> fields;
};

// The rows of sweep.csv with the fields of `columns`, in that order. Errors: an empty table, a
// missing column, a row whose field count differs from the header.
Result<std::vector<SweepRow>> sweep_rows(const std::string& sweep_csv, const std::vector<std::string>& columns) {
  std::istringstream in(sweep_csv);
  std::string line;
  if (!std::getline(in, line)) return Error{"sweep.csv: empty"};
  const auto header = csv_record(line);
  std::vector<std::size_t> at;
  for (const auto& name : columns) {
    auto c = column_of(header, name);
    if (!c) return c.error();
    at.push_back(*c);
  }
  std::vector<SweepRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto f = csv_record(line);
    if (f.size() != header.size())
      return Error{"sweep.csv:" + std::to_string(line_no) + ": field count differs from the header"};
    SweepRow row{line_no, {}};
    for (std::size_t c : at) row.fields.push_back(f[c]);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::optional<double> MapCell::settling_advantage() const {
  if (!settle_a || !settle_b) return std::nullopt;
  if (*settle_b > 0) return 1 - *settle_a / *settle_b;
  return *settle_a == 0 ? std::optional<double>(0.0) : std::nullopt;
}

std::optional<double> MapCell::cycle_advantage() const {
  if (!cycle_a || !cycle_b || !(*cycle_b > 0)) return std::nullopt;
  return 1 - *cycle_a / *cycle_b;
}

Result<AdvantageMap> advantage_map(const std::string& sweep_csv, const std::string& x_key, const std::string& y_key,
                                   const std::string& a, const std::string& b) {
  auto rows = sweep_rows(sweep_csv, {x_key, y_key, "profile", "settling_time", "cycle_time"});
  if (!rows) return rows.error();
  AdvantageMap m{x_key, y_key, a, b, {}, {}, {}};
  std::map<std::pair<double, double>, MapCell> cells;
  int seen_a = 0, seen_b = 0;
  for (const auto& [line_no, f] : *rows) {
    const auto x = first_number(f[0]), y = first_number(f[1]);
    if (!x || !y)
      return Error{"sweep.csv:" + std::to_string(line_no) + ": no number in '" + f[0] + "' or '" + f[1] + "'"};
    MapCell& cell = cells[{*x, *y}];
    cell.x = *x;
    cell.y = *y;
    if (f[2] == a) {
      cell.settle_a = number_or_null(f[3]);
      cell.cycle_a = number_or_null(f[4]);
      ++seen_a;
    } else if (f[2] == b) {
      cell.settle_b = number_or_null(f[3]);
      cell.cycle_b = number_or_null(f[4]);
      ++seen_b;
    }
  }
  if (seen_a == 0 || seen_b == 0) return Error{"sweep.csv: no run of profile '" + (seen_a == 0 ? a : b) + "'"};
  for (const auto& [key, c] : cells) {
    m.xs.push_back(key.first);
    m.ys.push_back(key.second);
  }
  std::sort(m.xs.begin(), m.xs.end());
  m.xs.erase(std::unique(m.xs.begin(), m.xs.end()), m.xs.end());
  std::sort(m.ys.begin(), m.ys.end());
  m.ys.erase(std::unique(m.ys.begin(), m.ys.end()), m.ys.end());
  for (double x : m.xs) {
    for (double y : m.ys) {
      const auto it = cells.find({x, y});
      m.cells.push_back(it != cells.end() ? it->second : MapCell{x, y, {}, {}, {}, {}});
    }
  }
  return m;
}

std::string advantage_map_csv(const AdvantageMap& m) {
  std::ostringstream os;
  os << m.x_key << ',' << m.y_key << ",settle_" << m.a << " [s],settle_" << m.b << " [s],cycle_" << m.a << " [s],cycle_"
     << m.b << " [s],settling_advantage [1],cycle_advantage [1]\n";
  for (const auto& c : m.cells) {
    os << num(c.x) << ',' << num(c.y) << ',' << num(c.settle_a) << ',' << num(c.settle_b) << ',' << num(c.cycle_a)
       << ',' << num(c.cycle_b) << ',' << num(c.settling_advantage()) << ',' << num(c.cycle_advantage()) << '\n';
  }
  return os.str();
}

std::string advantage_map_markdown(const AdvantageMap& m, double lo, double hi) {
  int in_band = 0, above = 0, below = 0, undefined = 0, cycle_win = 0, cycle_known = 0;
  for (const auto& c : m.cells) {
    const auto s = c.settling_advantage();
    if (!s) {
      ++undefined;
    } else if (*s < lo) {
      ++below;
    } else if (*s > hi) {
      ++above;
    } else {
      ++in_band;
    }
    if (const auto cy = c.cycle_advantage()) {
      ++cycle_known;
      cycle_win += *cy > 0;
    }
  }
  const double n = static_cast<double>(m.cells.size());
  std::ostringstream os;
  os << "# " << m.a << " against " << m.b << " over " << m.x_key << " x " << m.y_key << "\n\n"
     << m.xs.size() << " x " << m.ys.size() << " cells. Settling advantage = 1 - settle(" << m.a << ") / settle(" << m.b
     << "); cycle advantage = 1 - cycle(" << m.a << ") / cycle(" << m.b << ").\n\n"
     << "| settling advantage | cells | share |\n|---|---:|---:|\n"
     << "| below " << pct(lo) << " | " << below << " | " << pct(below / n) << " |\n"
     << "| " << pct(lo) << " to " << pct(hi) << " | " << in_band << " | " << pct(in_band / n) << " |\n"
     << "| above " << pct(hi) << " | " << above << " | " << pct(above / n) << " |\n"
     << "| undefined (not settled) | " << undefined << " | " << pct(undefined / n) << " |\n\n"
     << m.a << " wins the cycle in " << cycle_win << " of " << cycle_known << " cells where both settled.\n\n"
     << "| " << m.x_key << " | settling advantage min | max | " << m.a << " wins the cycle at " << m.y_key << " |\n"
     << "|---:|---:|---:|---|\n";
  for (std::size_t i = 0; i < m.xs.size(); ++i) {
    double mn = INFINITY, mx = -INFINITY;
    std::string wins;
    for (std::size_t j = 0; j < m.ys.size(); ++j) {
      const auto& c = m.cells[i * m.ys.size() + j];
      if (const auto s = c.settling_advantage()) {
        mn = std::min(mn, *s);
        mx = std::max(mx, *s);
      }
      if (const auto cy = c.cycle_advantage(); cy && *cy > 0) {
        if (!wins.empty()) wins += ' ';
        wins += num(c.y);
      }
    }
    os << "| " << num(m.xs[i]) << " | " << (std::isfinite(mn) ? pct(mn) : "—") << " | "
       << (std::isfinite(mx) ? pct(mx) : "—") << " | " << (wins.empty() ? "—" : wins) << " |\n";
  }
  return os.str();
}

Result<std::vector<std::string>> write_advantage_plots(const AdvantageMap& m, const std::string& dir,
                                                       const std::string& title, double lo, double hi) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create (" + ec.message() + ")"};
  // every cell the same size, whatever the spacing of the swept values: cell (i, j) is the
  // unit square at (i, j), the axes labelled with the values. $<name> holds "i j advantage"
  // rows; on a small map $<name>_light and $<name>_dark hold "i j label" rows for the cells'
  // percentages (or "n/s" where a profile never settled), black on light cells, white on dark
  const bool labelled = m.xs.size() * m.ys.size() <= kMaxLabelledCells;
  auto blocks = [&](const std::string& name, bool settling, double dark) {
    std::ostringstream image, light, dark_labels;
    for (std::size_t i = 0; i < m.xs.size(); ++i) {
      for (std::size_t j = 0; j < m.ys.size(); ++j) {
        const auto& c = m.cells[i * m.ys.size() + j];
        const auto v = settling ? c.settling_advantage() : c.cycle_advantage();
        const bool known = v && std::isfinite(*v);
        image << i << ' ' << j << ' ' << gp_num(v) << '\n';
        (known && std::abs(*v) > dark ? dark_labels : light)
            << i << ' ' << j << " \"" << (known ? pct(*v) : std::string("n/s")) << "\"\n";
      }
    }
    std::ostringstream os;
    os << '$' << name << " << EOD\n" << image.str() << "EOD\n";
    if (labelled) {
      os << '$' << name << "_light << EOD\n" << light.str() << "EOD\n";
      os << '$' << name << "_dark << EOD\n" << dark_labels.str() << "EOD\n";
    }
    return os.str();
  };
  auto plot = [&](const std::string& name) {
    std::ostringstream p;
    p << "plot $" << name << " using 1:2:3 with image notitle";
    if (labelled) {
      p << ", $" << name << "_light using 1:2:3 with labels font 'Sans,9' notitle, $" << name
        << "_dark using 1:2:3 with labels font 'Sans,9' textcolor rgb 'white' notitle";
    }
    p << '\n';
    return p.str();
  };
  // the tick labels: every value, or every k-th on a dense axis
  auto tics = [&](const std::vector<double>& values) {
    const std::size_t every = std::max<std::size_t>(1, (values.size() + kMaxTicks - 1) / kMaxTicks);
    std::ostringstream t;
    t << '(';
    for (std::size_t i = 0; i < values.size(); i += every)
      t << (i > 0 ? ", " : "") << '"' << num(values[i]) << "\" " << i;
    t << ')';
    return t.str();
  };
  std::vector<AtomicPath> outputs;
  outputs.reserve(2);
  outputs.emplace_back((fs::path(dir) / "settling_advantage.png").string());
  outputs.emplace_back((fs::path(dir) / "cycle_advantage.png").string());
  const std::string l = num(lo), h = num(hi);
  std::ostringstream script;
  // cells with no value (a profile never settled) let the grey background through
  script << blocks("settle", true, 0.7) << blocks("cycle", false, 0.4)
         << "set terminal pngcairo noenhanced size 1100,700 font 'Sans,11'\n"
         << "set xlabel " << quote(m.x_key) << "\nset ylabel " << quote(m.y_key)
         << "\nset xrange [-0.5:" << m.xs.size() - 0.5 << "]\nset yrange [-0.5:" << m.ys.size() - 0.5 << "]\nset xtics "
         << tics(m.xs) << "\nset ytics " << tics(m.ys) << "\nset tics out nomirror\n"
         << "set object 1 rectangle from graph 0,0 to graph 1,1 behind fillcolor rgb '#c8c8c8' fillstyle solid "
            "noborder\n";
  script << "set output " << quote(outputs[0].temp_path()) << "\nset cbrange [-1:1]\n"
         << "set palette defined (-1 '#b2182b', 0 '#f7f7f7', " << l << " '#92c5de', " << l << " '#ffd700', " << h
         << " '#ffd700', " << h << " '#4393c3', 1 '#053061')\n"
         << "set title " << quote(title) << ".\"\\n\"."
         << quote("1 - settle(" + m.a + ") / settle(" + m.b + ")   gold: " + pct(lo) + " to " + pct(hi) +
                  "   grey (n/s): not settled")
         << '\n'
         << plot("settle");
  script << "set output " << quote(outputs[1].temp_path()) << '\n'
         << "set palette defined (-1 '#b2182b', 0 '#f7f7f7', 1 '#053061')\nset cbrange [-0.6:0.6]\n"
         << "set title " << quote(title) << ".\"\\n\"."
         << quote("1 - cycle(" + m.a + ") / cycle(" + m.b + ")   blue: " + m.a + " finishes first") << '\n'
         << plot("cycle");
  return run_gnuplot(script.str(), outputs);
}

Result<ProfileLines> profile_lines(const std::string& sweep_csv, const std::string& x_key) {
  auto rows = sweep_rows(sweep_csv, {x_key, "profile", "settling_time", "cycle_time"});
  if (!rows) return rows.error();
  struct Point {
    std::optional<double> settle, cycle;
  };
  std::map<std::string, std::map<double, Point>> by_profile;
  ProfileLines l;
  l.x_key = x_key;
  for (const auto& [line_no, f] : *rows) {
    const auto x = first_number(f[0]);
    if (!x) return Error{"sweep.csv:" + std::to_string(line_no) + ": no number in '" + f[0] + "'"};
    const std::string& profile = f[1];
    if (!by_profile.count(profile)) l.profiles.push_back(profile);
    auto& points = by_profile[profile];
    if (points.count(*x)) {
      return Error{"sweep.csv:" + std::to_string(line_no) + ": a second run of " + profile + " at " + x_key + " = " +
                   f[0] + ": the sweep varies another key (map it with --y)"};
    }
    points[*x] = Point{number_or_null(f[2]), number_or_null(f[3])};
    l.xs.push_back(*x);
  }
  if (l.profiles.empty()) return Error{"sweep.csv: no runs"};
  std::sort(l.xs.begin(), l.xs.end());
  l.xs.erase(std::unique(l.xs.begin(), l.xs.end()), l.xs.end());
  for (const auto& p : l.profiles) {
    std::vector<std::optional<double>> settle, cycle;
    for (double x : l.xs) {
      const auto& points = by_profile[p];
      const auto it = points.find(x);
      settle.push_back(it == points.end() ? std::nullopt : it->second.settle);
      cycle.push_back(it == points.end() ? std::nullopt : it->second.cycle);
    }
    l.settle.push_back(std::move(settle));
    l.cycle.push_back(std::move(cycle));
  }
  return l;
}

std::string profile_lines_csv(const ProfileLines& l) {
  std::ostringstream os;
  os << l.x_key;
  for (const auto& p : l.profiles) os << ",settle_" << p << " [s],cycle_" << p << " [s]";
  os << '\n';
  for (std::size_t i = 0; i < l.xs.size(); ++i) {
    os << num(l.xs[i]);
    for (std::size_t k = 0; k < l.profiles.size(); ++k) os << ',' << num(l.settle[k][i]) << ',' << num(l.cycle[k][i]);
    os << '\n';
  }
  return os.str();
}

std::string profile_lines_markdown(const ProfileLines& l) {
  std::ostringstream os;
  auto table = [&](const char* what, const std::vector<std::vector<std::optional<double>>>& v, bool bold_min) {
    os << "\n" << what << " [s] against " << l.x_key << " (– : not settled)\n\n| " << l.x_key << " |";
    for (const auto& p : l.profiles) os << ' ' << p << " |";
    os << "\n|---:|";
    for (std::size_t k = 0; k < l.profiles.size(); ++k) os << "---:|";
    os << '\n';
    for (std::size_t i = 0; i < l.xs.size(); ++i) {
      std::optional<double> best;
      for (const auto& row : v) {
        if (row[i] && (!best || *row[i] < *best)) best = row[i];
      }
      os << "| " << num(l.xs[i]) << " |";
      for (const auto& row : v) {
        char buf[32];
        if (row[i]) std::snprintf(buf, sizeof buf, "%.4f", *row[i]);
        const bool bold = bold_min && row[i] && *row[i] == *best;
        os << ' ' << (row[i] ? (bold ? "**" + std::string(buf) + "**" : std::string(buf)) : std::string("–")) << " |";
      }
      os << '\n';
    }
  };
  os << "# " << l.profiles.size() << " profiles against " << l.x_key << "\n";
  table("Settling time", l.settle, false);
  table("Cycle time (move + settling; the shortest in bold)", l.cycle, true);
  return os.str();
}

Result<std::vector<std::string>> write_profile_line_plots(const ProfileLines& l, const std::string& dir,
                                                          const std::string& title) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create (" + ec.message() + ")"};
  std::vector<AtomicPath> outputs;
  outputs.reserve(2);
  outputs.emplace_back((fs::path(dir) / "settling_time.png").string());
  outputs.emplace_back((fs::path(dir) / "cycle_time.png").string());
  // one datablock per profile: x value (NaN where not settled: a gap in the line)
  std::ostringstream script;
  for (std::size_t k = 0; k < l.profiles.size(); ++k) {
    for (const auto* v : {&l.settle, &l.cycle}) {
      script << (v == &l.settle ? "$s" : "$c") << k << " << EOD\n";
      for (std::size_t i = 0; i < l.xs.size(); ++i) script << num(l.xs[i]) << ' ' << gp_num((*v)[k][i]) << '\n';
      script << "EOD\n";
    }
  }
  script << "set terminal pngcairo noenhanced size 1100,700 font 'Sans,11'\n"
         << "set xlabel " << quote(l.x_key) << "\nset grid\nset key outside right top\nset yrange [0:*]\n"
         << "set xrange [" << num(l.xs.front()) << ':' << num(l.xs.back()) << "]\n";
  auto plot = [&](const char* prefix) {
    std::ostringstream p;
    p << "plot ";
    for (std::size_t k = 0; k < l.profiles.size(); ++k) {
      p << (k > 0 ? ", " : "") << '$' << prefix << k << " using 1:2 with linespoints lw 2 pt 7 title "
        << quote(l.profiles[k]);
    }
    p << '\n';
    return p.str();
  };
  script << "set output " << quote(outputs[0].temp_path()) << "\nset ylabel 'settling time [s]'\nset title "
         << quote(title + "   settling after the move (gaps: not settled)") << '\n'
         << plot("s");
  script << "set output " << quote(outputs[1].temp_path()) << "\nset ylabel 'cycle time [s]'\nset title "
         << quote(title + "   cycle = move + settling") << '\n'
         << plot("c");
  return run_gnuplot(script.str(), outputs);
}

}  // namespace trajsim::sim
