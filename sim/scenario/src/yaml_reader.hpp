// The one reader of YAML input (scenario and sweep files): typed values out of yaml-cpp
// nodes, every error naming the source, the line and the key path ("FILE:LINE: KEY.PATH:
// what is wrong"). Private to the scenario area.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "trajsim/io/text.hpp"
#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

using Err = std::optional<Error>;

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  Error error(const YAML::Node& at, const std::string& path, const std::string& what) const {
    const auto mark = at.Mark();
    std::string where = source_;
    if (!mark.is_null()) {
      where += ':';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + std::string
      where += std::to_string(mark.line + 1);
    }
    where += ": ";
    where += path;
    where += ": ";
    where += what;
    return Error{one_line(where)};  // a quoted value may hold a line break
  }

  // every key of the map is one of `known`, and none repeats (YAML parsers keep one silently)
  Err known_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> known) const {
    if (!map.IsMap()) return error(map, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    std::set<std::string> names(known.begin(), known.end()), seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar())
        return error(kv.first, path.empty() ? "(top level)" : path, "a key must be a plain name");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) return error(kv.first, join(path, key), "duplicate key");
      if (!names.count(key)) {
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        return error(kv.first, join(path, key), "unknown key (known here: " + list + ")");
      }
    }
    return std::nullopt;
  }

  Err number(const YAML::Node& n, const std::string& path, double& out) const {
    if (!n.IsScalar()) return error(n, path, "expected a number");
    // a decimal number beyond a double's range reads as what it is, not as "not a number"
    // (1e400) or as 0 (1e-400)
    const std::string& text = n.Scalar();
    errno = 0;
    char* end = nullptr;
    const double parsed = std::strtod(text.c_str(), &end);
    const bool whole = !text.empty() && end == text.c_str() + text.size();
    const bool out_of_range = whole && errno == ERANGE;
    const auto mantissa_nonzero = [&] {
      const auto e = text.find_first_of("eE");
      return text.substr(0, e).find_first_of("123456789") != std::string::npos;
    };
    if (out_of_range && std::isinf(parsed)) {
      return error(n, path, text + " is beyond the range of a double (the largest is 1.8e308)");
    }
    if (out_of_range && parsed == 0 && mantissa_nonzero()) {
      return error(n, path, text + " is too small for a double: it would read as 0 (the smallest is 4.9e-324)");
    }
    try {
      out = n.as<double>();
    } catch (const YAML::Exception&) {
      return error(n, path, "expected a number, got '" + text + "'");
    }
    if (!std::isfinite(out)) return error(n, path, "expected a finite number, got " + text);
    return std::nullopt;
  }

  Err positive(const YAML::Node& n, const std::string& path, double& out) const {
    if (auto e = number(n, path, out)) return e;
    if (!(out > 0)) return error(n, path, format_number(out) + " must be positive");
    return std::nullopt;
  }

  // a number, or a list of numbers
  Err numbers(const YAML::Node& n, const std::string& path, std::vector<double>& out) const {
    out.clear();
    if (n.IsScalar()) {
      double x;
      if (auto e = number(n, path, x)) return e;
      out.push_back(x);
      return std::nullopt;
    }
    if (!n.IsSequence() || n.size() == 0) return error(n, path, "expected a number or a list of numbers");
    for (size_t i = 0; i < n.size(); ++i) {
      double x;
      if (auto e = number(n[i], path + "[" + std::to_string(i) + "]", x)) return e;
      out.push_back(x);
    }
    return std::nullopt;
  }

  Err text(const YAML::Node& n, const std::string& path, std::string& out) const {
    if (!n.IsScalar()) return error(n, path, "expected a string");
    out = n.Scalar();
    return std::nullopt;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

inline bool present(const YAML::Node& n) { return n && !n.IsNull(); }

/// YAML::Load of `text` and `read(reader, root)` on it (a Result<T>): an empty document is
/// "SOURCE: empty WHAT"; a parse error, or a node of a shape no check of `read` foresaw (found
/// by fuzz/fuzz_scenario.cpp), is "SOURCE:LINE: malformed YAML: ...". The entry of the
/// scenario, ROS trajectory and MoveIt joint-limits readers.
template <class T, class Read>
Result<T> parse_yaml(const std::string& text, const std::string& source, const char* what, Read read) {
  const YamlReader r(source);
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) return Error{source + ": empty " + what};
    return read(r, root);
  } catch (const YAML::Exception& e) {
    return Error{source + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) +
                 ": malformed YAML: " + one_line(e.msg)};
  }
}

}  // namespace trajsim::sim
