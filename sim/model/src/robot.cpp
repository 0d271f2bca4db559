#include "trajsim/model/robot.hpp"

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include <Eigen/Dense>

#include "import_text.hpp"
#include "trajsim/model/model_inspection.hpp"

namespace trajsim::sim {
namespace {

// a model the robot owns (and its copies share), deleted with the last of them
std::shared_ptr<const mjModel> owned(mjModel* m) {
  return std::shared_ptr<const mjModel>(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
// the name the MJCF text takes inside the virtual file system
constexpr const char* kVfsModelName = "trajsim_model.xml";

using detail::quote;

// MuJoCo's multi-line messages as one line
std::string one_line(const char* text) {
  std::string out;
  bool space = false;
  for (const char* c = text; *c != '\0'; ++c) {
    if (std::isspace(static_cast<unsigned char>(*c))) {
      space = !out.empty();
    } else {
      if (space) out += ' ';
      space = false;
      out += *c;
    }
  }
  return out.empty() ? "unknown MuJoCo error" : out;
}

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

const char* name_at(const mjModel* m, int adr) { return m->names + adr; }

// an mjVFS (large: allocated on the heap) that frees its files
class Vfs {
 public:
  Vfs() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  ~Vfs() { mj_deleteVFS(vfs_.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;

  std::optional<Error> add(const std::string& name, const void* data, std::size_t size) {
    if (name.size() >= mjMAXVFSNAME) return Error{"file name " + quote(name) + " is too long for MuJoCo's VFS"};
    if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      return Error{"file " + quote(name) + " is too large for MuJoCo's VFS"};
    }
    // 1: full, 2: repeated name
    const int rc = mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(size));
    if (rc == 1) return Error{"MuJoCo's VFS is full (" + std::to_string(mjMAXVFS) + " files)"};
    if (rc == 2) return Error{"file " + quote(name) + " is in MuJoCo's VFS twice"};
    const int i = mj_findFileVFS(vfs_.get(), name.c_str());
    if (rc != 0 || i < 0) return Error{"cannot add " + quote(name) + " to MuJoCo's VFS"};
    if (size > 0) std::memcpy(vfs_->filedata[i], data, size);
    return std::nullopt;
  }

  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

}  // namespace

namespace {

// MJCF text and its in-memory assets, compiled through MuJoCo's virtual file system
Result<mjModel*> compile_mjcf(const MjcfModel& mjcf, const std::string& source) {
  Vfs vfs;
  if (auto e = vfs.add(kVfsModelName, mjcf.xml.data(), mjcf.xml.size())) return in_context(source, *e);
  for (const auto& asset : mjcf.assets) {
    if (auto e = vfs.add(asset.name, asset.data.data(), asset.data.size())) return in_context(source, *e);
  }
  // compile; the VFS may go once the model exists
  char error[1024] = "";
  mjModel* m = mj_loadXML(kVfsModelName, vfs.get(), error, sizeof error);
  if (m == nullptr) return Error{source + ": " + one_line(error)};
  return m;
}

// the compiled model of a file: URDF through the importer (its assets in a VFS), MJCF directly
Result<mjModel*> compile_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + ": no such file"};
  if (!fs::is_regular_file(path, ec)) return Error{path + ": not a regular file"};
  const std::string ext = lowercase(fs::path(path).extension().string());
  if (ext == ".urdf") {
    auto mjcf = import_urdf_file(path);
    if (!mjcf) return mjcf.error();
    return compile_mjcf(*mjcf, path);
  }
  if (ext != ".xml") {
    return Error{path + ": unknown file extension " + quote(ext) + " (expected .xml for MJCF or .urdf)"};
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) return Error{path + ": " + one_line(error)};
  return m;
}

}  // namespace

Result<Robot> Robot::load(const std::string& path, const std::string& tool_site) {
  auto m = compile_file(path);
  if (!m) return m.error();
  return from_model(*m, path, fs::path(path).stem().string(), tool_site);
}

Result<ModelReport> Robot::inspect(const std::string& path, const std::string& tool_site) {
  auto m = compile_file(path);
  if (!m) return m.error();
  ModelReport report = inspect_model(*m, tool_site);
  if (report.name.empty()) report.name = fs::path(path).stem().string();
  mj_deleteModel(*m);
  return report;
}

Result<Robot> Robot::from_mjcf_string(const std::string& xml, const std::string& source, const std::string& tool_site) {
  return from_mjcf(MjcfModel{xml, {}}, source, tool_site);
}

Result<Robot> Robot::from_mjcf(const MjcfModel& mjcf, const std::string& source, const std::string& tool_site) {
  auto m = compile_mjcf(mjcf, source);
  if (!m) return m.error();
  return from_model(*m, source, fs::path(source).stem().string(), tool_site);
}

Result<Robot> Robot::from_model(mjModel* raw, const std::string& source, const std::string& fallback_name,
                                const std::string& tool_site) {
  Robot robot;
  robot.model_ = owned(raw);
  const mjModel* m = raw;
  robot.name_ = m->nnames > 0 && m->names[0] != '\0' ? std::string(m->names) : fallback_name;

  // every unmet convention at once (model_inspection.hpp)
  const ModelReport report = inspect_model(m, tool_site);
  if (!report.problems.empty()) {
    std::string message = source + ": ";
    if (report.problems.size() > 1)
      message += std::to_string(report.problems.size()) + " problems (trajsim inspect lists the model): ";
    for (std::size_t i = 0; i < report.problems.size(); ++i) message += (i ? "; " : "") + report.problems[i];
    return Error{message};
  }

  // the controlled joints, in model order, each with its actuator (found by its joint)
  std::vector<int> actuator_of(m->njnt, -1);
  for (int a = 0; a < m->nu; ++a) actuator_of[m->actuator_trnid[2 * a]] = a;
  for (int j = 0; j < m->njnt; ++j) {
    const int a = actuator_of[j];
    if (a < 0) continue;
    JointInfo info;
    info.name = name_at(m, m->name_jntadr[j]);
    info.type = m->jnt_type[j] == mjJNT_HINGE ? JointType::revolute : JointType::prismatic;
    info.joint_id = j;
    info.qpos_adr = m->jnt_qposadr[j];
    info.dof_adr = m->jnt_dofadr[j];
    info.actuator_id = a;
    info.lower = m->jnt_limited[j] ? m->jnt_range[2 * j] : -kInf;
    info.upper = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : kInf;
    info.effort_limit = m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a + 1] : kInf;
    info.velocity_limit = report.joints[j].velocity_limit.value_or(kInf);
    robot.joints_.push_back(info);
  }

  // passive joints: hinges and slides without a motor, in model order
  for (int j = 0; j < m->njnt; ++j) {
    if (actuator_of[j] >= 0 || (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)) continue;
    PassiveJointInfo info;
    info.name = name_at(m, m->name_jntadr[j]);
    info.type = m->jnt_type[j] == mjJNT_HINGE ? JointType::revolute : JointType::prismatic;
    info.joint_id = j;
    info.qpos_adr = m->jnt_qposadr[j];
    info.dof_adr = m->jnt_dofadr[j];
    info.stiffness = m->jnt_stiffness[j];
    info.damping = m->dof_damping[info.dof_adr];
    robot.passive_.push_back(info);
  }

  robot.tool_site_id_ = mj_name2id(m, mjOBJ_SITE, tool_site.c_str());
  robot.tool_site_name_ = tool_site;
  return robot;
}

DataPtr Robot::make_data() const {
  // mj_makeData only fails on out-of-memory, which MuJoCo reports through mju_error
  DataPtr d(mj_makeData(model_.get()));
  mj_forward(model_.get(), d.get());
  return d;
}

std::vector<std::string> Robot::joint_names() const {
  std::vector<std::string> out;
  for (const auto& j : joints_) out.push_back(j.name);
  return out;
}

Eigen::VectorXd Robot::lower_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].lower;
  return v;
}

Eigen::VectorXd Robot::upper_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].upper;
  return v;
}

Eigen::VectorXd Robot::velocity_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].velocity_limit;
  return v;
}

Eigen::VectorXd Robot::effort_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].effort_limit;
  return v;
}

Result<Robot> Robot::with_payload(double mass) const {
  if (!(std::isfinite(mass) && mass >= 0)) return invalid("payload mass", mass, "must be a finite number >= 0");
  if (mass == 0) return *this;
  mjModel* m = mj_copyModel(nullptr, model());
  if (m == nullptr) return Error{name_ + ": cannot copy the model to add a payload"};
  const int b = m->site_bodyid[tool_site_id_];
  if (b == 0) {
    mj_deleteModel(m);
    return Error{name_ + ": the tool site is on the world body; a payload there would not move"};
  }
  // everything in the body frame: the body's own inertia at its centre of mass, the payload at the site
  const Eigen::Map<const Eigen::Vector3d> site(m->site_pos + 3 * tool_site_id_);
  const Eigen::Vector3d com(m->body_ipos + 3 * b);
  const double body_mass = m->body_mass[b];
  double rot[9];
  mju_quat2Mat(rot, m->body_iquat + 4 * b);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rot);
  const Eigen::Vector3d principal(m->body_inertia + 3 * b);
  // parallel-axis theorem about the combined centre of mass
  const double total = body_mass + mass;
  const Eigen::Vector3d c = (body_mass * com + mass * site) / total;
  auto shift = [](double mass_, const Eigen::Vector3d& r) {
    return mass_ * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  };
  const Eigen::Matrix3d inertia = R * principal.asDiagonal() * R.transpose() + shift(body_mass, com - c) +
                                  shift(mass, site - c);
  // back to principal axes, as MuJoCo stores them (a right-handed frame)
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> axes_rm = axes;
  m->body_mass[b] = total;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * b + k] = c(k);
    m->body_inertia[3 * b + k] = std::max(0.0, eig.eigenvalues()(k));
  }
  mju_mat2Quat(m->body_iquat + 4 * b, axes_rm.data());
  // derived constants (subtree masses, inverse weights) from the new inertia
  mjData* d = mj_makeData(m);
  mj_setConst(m, d);
  mj_deleteData(d);

  Robot out = *this;
  out.model_ = owned(m);
  return out;
}

Result<Robot> Robot::with_passive_parameters(const std::vector<double>& stiffness,
                                             const std::vector<double>& damping) const {
  const size_t n = passive_.size();
  if (stiffness.size() != n || damping.size() != n) {
    return Error{name_ + ": " + std::to_string(stiffness.size()) + " stiffness and " + std::to_string(damping.size()) +
                 " damping values for " + std::to_string(n) + " passive joints"};
  }
  for (size_t i = 0; i < n; ++i) {
    const std::string where = "passive joint " + quote(passive_[i].name);
    if (!(std::isfinite(stiffness[i]) && stiffness[i] >= 0)) {
      return invalid(where + " stiffness", stiffness[i], "must be a finite number >= 0");
    }
    if (!(std::isfinite(damping[i]) && damping[i] >= 0)) {
      return invalid(where + " damping", damping[i], "must be a finite number >= 0");
    }
  }
  mjModel* m = mj_copyModel(nullptr, model());
  if (m == nullptr) return Error{name_ + ": cannot copy the model to set its compliance"};
  // plain parameters: no derived constant depends on them
  Robot out = *this;
  for (size_t i = 0; i < n; ++i) {
    m->jnt_stiffness[passive_[i].joint_id] = stiffness[i];
    m->dof_damping[passive_[i].dof_adr] = damping[i];
    out.passive_[i].stiffness = stiffness[i];
    out.passive_[i].damping = damping[i];
  }
  out.model_ = owned(m);
  return out;
}

bool Robot::geoms_can_collide() const {
  const mjModel* m = model();
  if (m->npair > 0) return true;
  for (int a = 0; a < m->ngeom; ++a) {
    for (int b = a + 1; b < m->ngeom; ++b) {
      if (m->geom_bodyid[a] == m->geom_bodyid[b]) continue;
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a])) return true;
    }
  }
  return false;
}

bool Robot::contacts_enabled() const { return (model()->opt.disableflags & mjDSBL_CONTACT) == 0; }

Result<Robot> Robot::with_self_collision() const {
  mjModel* m = mj_copyModel(nullptr, model());
  if (m == nullptr) return Error{name_ + ": cannot copy the model to set its self-collision"};
  Robot out = *this;
  out.model_ = owned(m);
  // one bit per body that has collision geoms (the world body 0 included, for a fixture)
  std::vector<int> bit(static_cast<size_t>(m->nbody), -1);
  int bits = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    int& b = bit[static_cast<size_t>(m->geom_bodyid[g])];
    if (b < 0) b = bits++;
  }
  if (bits > 31) {
    return Error{name_ + ": contacts: self: " + std::to_string(bits) +
                 " bodies with collision geoms (one filter bit each: at most 31)"};
  }
  auto mask_of = [&](int body) { return bit[static_cast<size_t>(body)] < 0 ? 0 : 1 << bit[static_cast<size_t>(body)]; };
  // a link's neighbours: its nearest ancestor with collision geoms and the links whose
  // nearest such ancestor it is (the bodies between, e.g. a flexible joint's rotor, have none)
  auto link_parent = [&](int body) {
    int p = m->body_parentid[body];
    while (p > 0 && bit[static_cast<size_t>(p)] < 0) p = m->body_parentid[p];
    return p;
  };
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    const int body = m->geom_bodyid[g];
    int neighbours = mask_of(body) | mask_of(link_parent(body));
    for (int c = 1; c < m->nbody; ++c) {
      if (bit[static_cast<size_t>(c)] >= 0 && link_parent(c) == body) neighbours |= mask_of(c);
    }
    m->geom_contype[g] = mask_of(body);
    m->geom_conaffinity[g] = ((1 << bits) - 1) & ~neighbours;
  }
  m->opt.disableflags &= ~mjDSBL_CONTACT;
  return out;
}

std::string Robot::touching_at(const std::vector<double>& q) const {
  if (static_cast<int>(q.size()) != dof()) {
    throw std::invalid_argument("Robot::touching_at: " + std::to_string(q.size()) + " joint values for " +
                                std::to_string(dof()) + " joints");
  }
  const mjModel* m = model();
  DataPtr d = make_data();
  for (int i = 0; i < dof(); ++i) d->qpos[joints_[static_cast<size_t>(i)].qpos_adr] = q[static_cast<size_t>(i)];
  mj_forward(m, d.get());
  if (d->ncon == 0) return "";
  // the deepest contact
  int deepest = 0;
  for (int k = 1; k < d->ncon; ++k) {
    if (d->contact[k].dist < d->contact[deepest].dist) deepest = k;
  }
  const mjContact& c = d->contact[deepest];
  const char* b1 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom1]);
  const char* b2 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom2]);
  char depth[32];
  std::snprintf(depth, sizeof depth, "%.3g", -1000 * c.dist);
  return std::string(b1 ? b1 : "?") + " and " + (b2 ? b2 : "?") + " touch (" + depth + " mm deep; " +
         std::to_string(d->ncon) + (d->ncon == 1 ? " contact)" : " contacts)");
}

Result<Robot> Robot::with_contacts(bool enabled) const {
  if (contacts_enabled() == enabled) return *this;
  mjModel* m = mj_copyModel(nullptr, model());
  if (m == nullptr) return Error{name_ + ": cannot copy the model to set its contacts"};
  if (enabled) {
    m->opt.disableflags &= ~mjDSBL_CONTACT;
  } else {
    m->opt.disableflags |= mjDSBL_CONTACT;
  }
  Robot out = *this;
  out.model_ = owned(m);
  return out;
}

}  // namespace trajsim::sim
