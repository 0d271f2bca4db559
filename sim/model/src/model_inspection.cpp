#include "trajsim/model/model_inspection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "import_text.hpp"
#include "trajsim/io/text.hpp"

namespace trajsim::sim {
namespace {

constexpr const char* kVelocityPrefix = "velocity_limit:";

using detail::quote;
const char* name_at(const mjModel* m, int adr) { return m->names + adr; }
std::string num(double v) { return format_value("%.6g", v); }

const char* joint_type(int t) {
  switch (t) {
    case mjJNT_HINGE: return "hinge";
    case mjJNT_SLIDE: return "slide";
    case mjJNT_BALL: return "ball";
    default: return "free";
  }
}

const char* transmission(int t) {
  switch (t) {
    case mjTRN_JOINT: return "joint";
    case mjTRN_JOINTINPARENT: return "jointinparent";
    case mjTRN_SLIDERCRANK: return "slidercrank";
    case mjTRN_TENDON: return "tendon";
    case mjTRN_SITE: return "site";
    default: return "other";
  }
}

std::string list(const mjtNum* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

// what kind of actuator a = what MuJoCo computes from ctrl
std::string actuator_kind(const mjModel* m, int a) {
  const mjtNum* gain = m->actuator_gainprm + mjNGAIN * a;
  const mjtNum* bias = m->actuator_biasprm + mjNBIAS * a;
  if (m->actuator_dyntype[a] != mjDYN_NONE) return "actuator with activation dynamics";
  if (m->actuator_biastype[a] == mjBIAS_AFFINE && bias[1] < 0) return "position servo";
  if (m->actuator_biastype[a] == mjBIAS_AFFINE && bias[2] < 0) return "velocity servo";
  if (m->actuator_biastype[a] != mjBIAS_NONE || std::any_of(bias, bias + 3, [](mjtNum b) { return b != 0.0; })) {
    return "biased actuator";
  }
  if (m->actuator_gaintype[a] != mjGAIN_FIXED) return "actuator with a non-fixed gain";
  if (m->actuator_gear[6 * a] == 1.0 && gain[0] == 1.0) return "torque motor";
  return "scaled motor";
}

// the MJCF a torque motor for joint j would be, with actuator a's force range as its limit
std::string motor_fix(const mjModel* m, int a, const std::string& joint) {
  std::string fix = "<motor joint=\"" + joint + "\" gear=\"1\"";
  std::optional<double> limit;
  if (m->actuator_forcelimited[a]) {
    limit = std::max(std::abs(m->actuator_forcerange[2 * a]), std::abs(m->actuator_forcerange[2 * a + 1]));
  }
  if (limit && *limit > 0) fix += " ctrllimited=\"true\" ctrlrange=\"-" + num(*limit) + " " + num(*limit) + "\"";
  return fix + "/>";
}

}  // namespace

ModelReport inspect_model(const mjModel* m, const std::string& tool_site) {
  ModelReport r;
  r.name = m->nnames > 0 ? std::string(m->names) : "";
  r.tool_site = tool_site;
  auto problem = [&](const std::string& p) { r.problems.push_back(p); };

  // joints
  for (int j = 0; j < m->njnt; ++j) {
    ModelReport::Joint info;
    info.name = name_at(m, m->name_jntadr[j]);
    info.type = joint_type(m->jnt_type[j]);
    info.limited = m->jnt_limited[j] != 0;
    info.lower = m->jnt_range[2 * j];
    info.upper = m->jnt_range[2 * j + 1];
    info.armature = m->dof_armature[m->jnt_dofadr[j]];
    info.damping = m->dof_damping[m->jnt_dofadr[j]];
    info.stiffness = m->jnt_stiffness[j];
    r.joints.push_back(info);
  }

  // actuators: each a torque motor on its own hinge or slide
  if (m->nu == 0) {
    problem(
        "no actuators: trajsim drives each controlled joint with a torque motor. Fix: one <motor joint=\"J\" "
        "gear=\"1\"/> per joint to drive");
  }
  std::map<int, int> driven;  // joint -> actuator
  for (int a = 0; a < m->nu; ++a) {
    ModelReport::Actuator info;
    info.name = name_at(m, m->name_actuatoradr[a]);
    info.kind = actuator_kind(m, a);
    info.gear = m->actuator_gear[6 * a];
    if (m->actuator_ctrllimited[a]) info.effort_limit = m->actuator_ctrlrange[2 * a + 1];
    if (m->actuator_forcelimited[a]) info.force_limit = m->actuator_forcerange[2 * a + 1];
    std::string where = "actuator ";
    where += info.name.empty() ? std::to_string(a) : quote(info.name);
    if (m->actuator_trntype[a] != mjTRN_JOINT) {
      problem(where + ": acts through a " + transmission(m->actuator_trntype[a]) +
              " transmission; trajsim drives joints. Fix: joint=\"J\" (a joint transmission)");
      r.actuators.push_back(info);
      continue;
    }
    const int j = m->actuator_trnid[2 * a];
    info.joint = name_at(m, m->name_jntadr[j]);
    where += " (joint " + quote(info.joint) + ")";
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      problem(where + ": drives a " + std::string(joint_type(m->jnt_type[j])) +
              " joint; trajsim drives hinges and slides only");
    } else if (driven.count(j)) {
      problem(where + ": the joint has a second actuator, " + quote(r.actuators[driven[j]].name) +
              "; trajsim drives each joint with one");
    } else {
      driven[j] = a;
      r.joints[j].actuator = info.name.empty() ? std::to_string(a) : info.name;
    }
    const mjtNum* bias = m->actuator_biasprm + mjNBIAS * a;
    const mjtNum* gain = m->actuator_gainprm + mjNGAIN * a;
    const std::string fix = " Fix: " + motor_fix(m, a, info.joint) + " in its place";
    if (info.kind == "position servo" || info.kind == "velocity servo") {
      problem(where + ": a " + info.kind + " (biastype affine, biasprm " + list(bias, 3) + ", gainprm[0] " +
              num(gain[0]) + ": MJCF <" + (info.kind == "position servo" ? "position" : "velocity") +
              ">, or a default class that makes it one): MuJoCo would close its own loop around trajsim's "
              "torque." +
              fix);
    } else if (info.kind == "actuator with activation dynamics") {
      problem(where + ": has activation dynamics (dyntype " + std::to_string(m->actuator_dyntype[a]) +
              "): the torque would lag the command." + fix);
    } else if (info.kind == "biased actuator") {
      problem(where + ": has a bias (biastype " + std::to_string(m->actuator_biastype[a]) + ", biasprm " +
              list(bias, 3) + "): MuJoCo would add a force of its own." + fix);
    } else if (info.kind == "actuator with a non-fixed gain") {
      problem(where + ": its gain depends on the state (gaintype " + std::to_string(m->actuator_gaintype[a]) + ")." +
              fix);
    } else if (info.kind == "scaled motor") {
      problem(where + ": gear " + num(info.gear) + " and gain " + num(gain[0]) +
              " scale the command; trajsim commands the joint torque itself (gear 1, gain 1)." + fix);
    }
    if (m->actuator_ctrllimited[a] && info.kind == "torque motor") {
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      if (lo != -hi || !(hi > 0.0)) {
        problem(where + ": ctrlrange [" + num(lo) + ", " + num(hi) +
                "] is not symmetric; trajsim reads [-effort, effort] as the effort limit. Fix: ctrlrange=\"-" +
                num(std::max(std::abs(lo), std::abs(hi))) + " " + num(std::max(std::abs(lo), std::abs(hi))) + "\"");
      }
    }
    r.actuators.push_back(info);
  }

  // velocity limits from custom numerics, each naming a controlled joint
  const std::string prefix = kVelocityPrefix;
  for (int n = 0; n < m->nnumeric; ++n) {
    const std::string name = name_at(m, m->name_numericadr[n]);
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string joint = name.substr(prefix.size());
    const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
    if (j < 0 || !driven.count(j)) {
      problem("numeric " + quote(name) + ": " + quote(joint) + " is not a controlled joint");
      continue;
    }
    const double v = m->numeric_data[m->numeric_adr[n]];
    if (m->numeric_size[n] != 1 || !(v > 0.0)) {
      problem("numeric " + quote(name) + " = " + num(v) + ": must be one number > 0 [rad/s] or [m/s]");
      continue;
    }
    r.joints[j].velocity_limit = v;
  }

  // sites, bodies
  for (int s = 0; s < m->nsite; ++s) {
    r.sites.push_back({name_at(m, m->name_siteadr[s]), name_at(m, m->name_bodyadr[m->site_bodyid[s]])});
  }
  for (int b = 1; b < m->nbody; ++b) {
    r.bodies.push_back({name_at(m, m->name_bodyadr[b]), m->body_mass[b]});
    r.total_mass += m->body_mass[b];
  }

  // the tool
  r.tool_found = mj_name2id(m, mjOBJ_SITE, tool_site.c_str()) >= 0;
  if (!r.tool_found) {
    std::string sites;
    for (const auto& s : r.sites) sites += (sites.empty() ? "" : ", ") + quote(s.name);
    problem("no site named " + quote(tool_site) + " for the tool. Fix: " +
            (sites.empty() ? std::string("add <site name=\"tool\"/> to the tool's body (in a URDF, <tool link=\"L\" "
                                         "xyz=\"x y z\"/> in its <trajsim> overlay)")
                           : "name the tool site with the scenario's `tool:` key (this model's sites: " + sites +
                                 "), or add <site name=\"tool\"/> to the tool's body"));
  }
  return r;
}

std::string report_text(const ModelReport& r) {
  std::string t;
  char line[512];
  const auto inf_or = [](double v, const char* unit) {
    return std::isfinite(v) ? format_value("%.4g", v) + " " + unit : std::string("-");
  };
  t += "model " + (r.name.empty() ? std::string("(unnamed)") : r.name) + "\n\njoints\n";
  std::snprintf(line, sizeof line, "  %-24s %-6s %-22s %-10s %-10s %-10s %-10s %s\n", "name", "type", "range",
                "armature", "damping", "stiffness", "vmax", "actuator");
  t += line;
  for (const auto& j : r.joints) {
    const bool hinge = j.type == "hinge";
    // appended piecewise: GCC 12 warns falsely (-Wstringop-overflow) on "x" + std::string
    std::string range = "unlimited";
    if (j.limited) {
      range = "[";
      range += format_value("%.4g", j.lower);
      range += ", ";
      range += format_value("%.4g", j.upper);
      range += hinge ? "] rad" : "] m";
    }
    std::snprintf(line, sizeof line, "  %-24s %-6s %-22s %-10.4g %-10.4g %-10.4g %-10s %s\n", j.name.c_str(),
                  j.type.c_str(), range.c_str(), j.armature, j.damping, j.stiffness,
                  j.velocity_limit ? format_value("%.4g", *j.velocity_limit).c_str() : "-",
                  j.actuator.empty() ? (j.type == "hinge" || j.type == "slide" ? "(passive: a spring)" : "-")
                                     : j.actuator.c_str());
    t += line;
  }
  t += "\nactuators\n";
  std::snprintf(line, sizeof line, "  %-24s %-24s %-18s %-6s %-12s %s\n", "name", "joint", "kind", "gear", "ctrl limit",
                "force limit");
  t += line;
  for (const auto& a : r.actuators) {
    std::snprintf(line, sizeof line, "  %-24s %-24s %-18s %-6.4g %-12s %s\n", a.name.c_str(), a.joint.c_str(),
                  a.kind.c_str(), a.gear, a.effort_limit ? inf_or(*a.effort_limit, "").c_str() : "-",
                  a.force_limit ? inf_or(*a.force_limit, "").c_str() : "-");
    t += line;
  }
  t += "\nsites\n";
  for (const auto& s : r.sites)
    t += "  " + s.name + " (body " + s.body + ")" + (s.name == r.tool_site ? "  <- tool" : "") + "\n";
  if (r.sites.empty()) t += "  (none)\n";
  t += "\nmasses [kg]\n";
  for (const auto& b : r.bodies) {
    std::snprintf(line, sizeof line, "  %-24s %.4g\n", b.name.c_str(), b.mass);
    t += line;
  }
  t += format_value("  total                    %.4g\n", r.total_mass);
  t += "\nwhat trajsim needs\n";
  if (r.problems.empty()) {
    t += "  ready: every actuator a torque motor on its own joint, the tool site '" + r.tool_site + "'\n";
  } else {
    for (const auto& p : r.problems) t += "  - " + p + "\n";
  }
  return t;
}

}  // namespace trajsim::sim
