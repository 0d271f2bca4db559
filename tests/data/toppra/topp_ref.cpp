// topp_ref: reference time-optimal path parameterization using TOPP-RA's C++
// library (hungpham2511/toppra, cpp/), class toppra::algorithm::TOPPRA with the
// Seidel 2D-LP solver, joint velocity / acceleration / torque limits, torque
// from MuJoCo inverse dynamics (mj_inverse).
//
// Usage: topp_ref INPUT.txt   (format: see HOW.md)
//
// Output (stdout):
//   duration <T>            computed here from toppra's x = sd^2 profile
//   gridpoints <N+1>
//   s x                     (N+1 lines)
//   duration_toppra <T>     toppra::parametrizer::ConstAccel::getTimes().back()
#include <mujoco/mujoco.h>

#include <toppra/algorithm/toppra.hpp>
#include <toppra/constraint/joint_torque.hpp>
#include <toppra/constraint/linear_joint_acceleration.hpp>
#include <toppra/constraint/linear_joint_velocity.hpp>
#include <toppra/geometric_path/piecewise_poly_path.hpp>
#include <toppra/parametrizer/const_accel.hpp>
#include <toppra/solver/seidel.hpp>
#include <toppra/toppra.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "topp_ref: error: %s\n", msg.c_str());
  std::exit(2);
}

struct Segment {
  double s0, s1;
  std::vector<std::array<double, 4>> c;  // per joint: c0 c1 c2 c3 (ascending)
};

struct Input {
  std::string model;
  int J = -1;
  std::vector<int> dof, qpos;
  std::vector<double> vmax, amax, torque;
  int N = -1;
  toppra::DiscretizationType disc = toppra::Interpolation;
  bool disc_set = false;
  std::vector<Segment> segs;
  double xmax = 1e6;  // cap on sd^2 passed to setInitialXBounds (toppra default: 100)
};

// tokenizer that strips '#' comments
std::vector<std::string> tokenize(const std::string& path) {
  std::ifstream f(path);
  if (!f) die("cannot open input file " + path);
  std::vector<std::string> toks;
  std::string line;
  while (std::getline(f, line)) {
    auto h = line.find('#');
    if (h != std::string::npos) line.resize(h);
    std::istringstream ls(line);
    std::string t;
    while (ls >> t) toks.push_back(t);
  }
  return toks;
}

Input parse(const std::string& path) {
  auto toks = tokenize(path);
  size_t p = 0;
  auto next = [&](const char* what) -> const std::string& {
    if (p >= toks.size()) die(std::string("unexpected end of input while reading ") + what);
    return toks[p++];
  };
  auto num = [&](const char* what) -> double {
    const std::string& t = next(what);
    char* e = nullptr;
    double v = std::strtod(t.c_str(), &e);
    if (e == t.c_str() || *e != '\0') die(std::string("bad number '") + t + "' for " + what);
    return v;
  };
  auto inum = [&](const char* what) -> int {
    double v = num(what);
    if (v != std::floor(v)) die(std::string("expected integer for ") + what);
    return int(v);
  };
  Input in;
  int K = -1;
  while (p < toks.size()) {
    std::string key = toks[p++];
    if (key == "model") in.model = next("model");
    else if (key == "joints") in.J = inum("joints");
    else if (key == "dof" || key == "qpos" || key == "vmax" || key == "amax" || key == "torque") {
      if (in.J <= 0) die("'joints' must come before '" + key + "'");
      for (int i = 0; i < in.J; ++i) {
        if (key == "dof") in.dof.push_back(inum("dof"));
        else if (key == "qpos") in.qpos.push_back(inum("qpos"));
        else if (key == "vmax") in.vmax.push_back(num("vmax"));
        else if (key == "amax") in.amax.push_back(num("amax"));
        else in.torque.push_back(num("torque"));
      }
    } else if (key == "grid") in.N = inum("grid");
    else if (key == "discretization") {
      std::string d = next("discretization");
      if (d == "collocation") in.disc = toppra::Collocation;
      else if (d == "interpolation") in.disc = toppra::Interpolation;
      else die("unknown discretization " + d);
      in.disc_set = true;
    } else if (key == "xmax") in.xmax = num("xmax");
    else if (key == "segments") {
      if (in.J <= 0) die("'joints' must come before 'segments'");
      K = inum("segments");
      if (K <= 0) die("segments must be > 0");
      for (int k = 0; k < K; ++k) {
        Segment sg;
        sg.s0 = num("s_start");
        sg.s1 = num("s_end");
        sg.c.resize(in.J);
        for (int i = 0; i < in.J; ++i)
          for (int j = 0; j < 4; ++j) sg.c[i][j] = num("coefficient");
        in.segs.push_back(sg);
      }
    } else die("unknown keyword '" + key + "'");
  }
  if (in.model.empty()) die("missing 'model'");
  if (in.J <= 0) die("missing 'joints'");
  if ((int)in.dof.size() != in.J || (int)in.qpos.size() != in.J || (int)in.vmax.size() != in.J ||
      (int)in.amax.size() != in.J || (int)in.torque.size() != in.J)
    die("dof/qpos/vmax/amax/torque must each be given with J entries");
  if (in.N < 1) die("missing or bad 'grid'");
  if (!in.disc_set) die("missing 'discretization'");
  if (in.segs.empty()) die("missing 'segments'");
  for (size_t k = 0; k < in.segs.size(); ++k) {
    if (!(in.segs[k].s1 > in.segs[k].s0)) die("segment with s_end <= s_start");
    if (k > 0 && std::fabs(in.segs[k].s0 - in.segs[k - 1].s1) > 1e-12) die("segments are not contiguous");
  }
  return in;
}

// Reference evaluation of the input spline straight from the input formula.
void evalRef(const Input& in, double s, int order, std::vector<double>& out) {
  size_t k = 0;
  while (k + 1 < in.segs.size() && s >= in.segs[k].s1) ++k;
  const Segment& sg = in.segs[k];
  double x = s - sg.s0;
  out.assign(in.J, 0.0);
  for (int i = 0; i < in.J; ++i) {
    const auto& c = sg.c[i];
    if (order == 0) out[i] = c[0] + c[1] * x + c[2] * x * x + c[3] * x * x * x;
    else if (order == 1) out[i] = c[1] + 2 * c[2] * x + 3 * c[3] * x * x;
    else out[i] = 2 * c[2] + 6 * c[3] * x;
  }
}

// Joint torque constraint with inverse dynamics from MuJoCo.
class MujocoTorque : public toppra::constraint::JointTorque {
 public:
  MujocoTorque(const mjModel* m, mjData* d, const std::vector<int>& dof, const std::vector<int>& qpos,
               const toppra::Vector& lo, const toppra::Vector& hi)
      : JointTorque(lo, hi, toppra::Vector()), m_(m), d_(d), dof_(dof), qpos_(qpos) {}

  void computeInverseDynamics(const toppra::Vector& q, const toppra::Vector& v, const toppra::Vector& a,
                              toppra::Vector& tau) override {
    mju_copy(d_->qpos, m_->qpos0, m_->nq);
    mju_zero(d_->qvel, m_->nv);
    mju_zero(d_->qacc, m_->nv);
    for (size_t i = 0; i < dof_.size(); ++i) {
      d_->qpos[qpos_[i]] = q[i];
      d_->qvel[dof_[i]] = v[i];
      d_->qacc[dof_[i]] = a[i];
    }
    mj_inverse(m_, d_);
    tau.resize(dof_.size());
    for (size_t i = 0; i < dof_.size(); ++i) tau[i] = d_->qfrc_inverse[dof_[i]];
  }

 private:
  const mjModel* m_;
  mjData* d_;
  std::vector<int> dof_, qpos_;
};

}  // namespace

int main(int argc, char** argv) {
  bool check = false;
  const char* inpath = nullptr;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--check") == 0) check = true;
    else if (!inpath) inpath = argv[k];
    else inpath = nullptr, argc = -1;
  }
  if (!inpath || argc < 0) {
    std::fprintf(stderr, "usage: %s [--check] INPUT.txt\n", argv[0]);
    return 1;
  }
  Input in = parse(inpath);
  const int J = in.J;

  // ---- MuJoCo model
  char err[1000] = "";
  mjModel* m = nullptr;
  const std::string& mp = in.model;
  if (mp.size() > 4 && mp.substr(mp.size() - 4) == ".xml")
    m = mj_loadXML(mp.c_str(), nullptr, err, sizeof(err));  // convenience only
  else m = mj_loadModel(mp.c_str(), nullptr);
  if (!m) die("cannot load model " + mp + " " + err);
  m->opt.disableflags |= mjDSBL_PASSIVE | mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  mjData* d = mj_makeData(m);
  for (int i = 0; i < J; ++i) {
    if (in.dof[i] < 0 || in.dof[i] >= m->nv) die("dof index out of range");
    if (in.qpos[i] < 0 || in.qpos[i] >= m->nq) die("qpos index out of range");
    int jnt = m->dof_jntid[in.dof[i]];
    int type = m->jnt_type[jnt];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
      std::fprintf(stderr, "topp_ref: warning: dof %d is not a hinge/slide joint\n", in.dof[i]);
    else if (m->jnt_qposadr[jnt] != in.qpos[i])
      std::fprintf(stderr, "topp_ref: warning: dof %d belongs to joint with qposadr %d != %d\n", in.dof[i],
                   m->jnt_qposadr[jnt], in.qpos[i]);
  }

  // ---- path. toppra's PiecewisePolyPath stores coefficients HIGHEST power
  // first: row 0 -> x^3, row 1 -> x^2, row 2 -> x, row 3 -> 1 (x = s - s_start).
  toppra::Matrices coeffs;
  std::vector<toppra::value_type> bps;
  for (const Segment& sg : in.segs) {
    toppra::Matrix C(4, J);
    for (int i = 0; i < J; ++i)
      for (int p = 0; p < 4; ++p) C(3 - p, i) = sg.c[i][p];
    coeffs.push_back(C);
    bps.push_back(sg.s0);
  }
  bps.push_back(in.segs.back().s1);
  auto path = std::make_shared<toppra::PiecewisePolyPath>(coeffs, bps);

  // self-check of the coefficient order against the input formula
  {
    double s0 = bps.front(), s1 = bps.back(), maxerr = 0;
    std::vector<double> ref;
    for (int k = 0; k <= 40; ++k) {
      double s = s0 + (s1 - s0) * k / 40.0;
      for (int o = 0; o < 3; ++o) {
        toppra::Vector v = path->eval_single(s, o);
        evalRef(in, s, o, ref);
        for (int i = 0; i < J; ++i) maxerr = std::max(maxerr, std::fabs(v[i] - ref[i]) / (1 + std::fabs(ref[i])));
      }
    }
    if (maxerr > 1e-9) die("path self-check failed (coefficient order?) err=" + std::to_string(maxerr));
  }

  // ---- constraints
  toppra::Vector vhi(J), ahi(J), thi(J);
  for (int i = 0; i < J; ++i) {
    vhi[i] = in.vmax[i];
    ahi[i] = in.amax[i];
    thi[i] = in.torque[i];
  }
  auto cvel = std::make_shared<toppra::constraint::LinearJointVelocity>(-vhi, vhi);
  auto cacc = std::make_shared<toppra::constraint::LinearJointAcceleration>(-ahi, ahi);
  auto ctrq = std::make_shared<MujocoTorque>(m, d, in.dof, in.qpos, -thi, thi);
  cacc->discretizationType(in.disc);
  ctrq->discretizationType(in.disc);
  toppra::LinearConstraintPtrs constraints{cvel, cacc, ctrq};

  // ---- algorithm
  toppra::algorithm::TOPPRA algo(constraints, path);
  algo.solver(std::make_shared<toppra::solver::Seidel>());
  algo.setN(in.N);  // uniform: Vector::LinSpaced(N+1, s_begin, s_end)
  toppra::Bound xb;
  xb << 0, in.xmax;
  algo.setInitialXBounds(xb);
  toppra::ReturnCode rc = algo.computePathParametrization(0, 0);
  if (rc != toppra::ReturnCode::OK) {
    std::fprintf(stderr, "topp_ref: toppra failed, return code %d\n%s\n", int(rc), algo.getErrorMessage().c_str());
    std::printf("duration inf\nstatus fail %d\n", int(rc));
    return 3;
  }
  const toppra::ParametrizationData& pd = algo.getParameterizationData();
  const toppra::Vector& gp = pd.gridpoints;
  toppra::Vector x = pd.parametrization;
  for (int i = 0; i < x.size(); ++i) {
    if (x[i] < 0) x[i] = 0;  // guard tiny negative round-off
    if (x[i] >= 0.999999 * in.xmax)
      std::fprintf(stderr, "topp_ref: warning: x[%d]=%g touches the xmax cap %g\n", i, x[i], in.xmax);
  }

  double T = 0;
  for (int i = 0; i + 1 < x.size(); ++i) T += 2 * (gp[i + 1] - gp[i]) / (std::sqrt(x[i]) + std::sqrt(x[i + 1]));

  double Ttoppra = NAN;
  try {
    toppra::parametrizer::ConstAccel ca(path, gp, x);
    Ttoppra = ca.getTimes()[ca.getTimes().size() - 1];
  } catch (const std::exception& e) {
    std::fprintf(stderr, "topp_ref: ConstAccel failed: %s\n", e.what());
  }

  if (check) {
    // Independent a-posteriori check (does not use toppra's a,b,c): for each
    // interval i with u_i = (x_{i+1}-x_i)/(2 ds), evaluate joint velocity,
    // acceleration and mj_inverse torque at (s_i, x_i, u_i) [collocation
    // point] and at (s_{i+1}, x_{i+1}, u_i) [the extra interpolation point].
    // Reports max |value|/limit for each constraint type.
    double r[2][3] = {{0, 0, 0}, {0, 0, 0}};
    std::vector<double> q, dq, ddq;
    toppra::Vector Q(J), V(J), A(J), tau(J);
    for (int i = 0; i + 1 < x.size(); ++i) {
      double u = (x[i + 1] - x[i]) / (2 * (gp[i + 1] - gp[i]));
      for (int e = 0; e < 2; ++e) {
        double s = gp[i + e], xx = x[i + e], sd = std::sqrt(xx);
        evalRef(in, s, 0, q);
        evalRef(in, s, 1, dq);
        evalRef(in, s, 2, ddq);
        for (int j = 0; j < J; ++j) {
          Q[j] = q[j];
          V[j] = dq[j] * sd;
          A[j] = dq[j] * u + ddq[j] * xx;
        }
        ctrq->computeInverseDynamics(Q, V, A, tau);
        for (int j = 0; j < J; ++j) {
          r[e][0] = std::max(r[e][0], std::fabs(V[j]) / in.vmax[j]);
          r[e][1] = std::max(r[e][1], std::fabs(A[j]) / in.amax[j]);
          r[e][2] = std::max(r[e][2], std::fabs(tau[j]) / in.torque[j]);
        }
      }
    }
    std::fprintf(stderr, "check: max |.|/limit at (s_i,x_i,u_i):     vel %.9f acc %.9f torque %.9f\n", r[0][0], r[0][1],
                 r[0][2]);
    std::fprintf(stderr, "check: max |.|/limit at (s_i+1,x_i+1,u_i): vel %.9f acc %.9f torque %.9f\n", r[1][0], r[1][1],
                 r[1][2]);
  }

  std::printf("duration %.12g\n", T);
  std::printf("gridpoints %d\n", int(gp.size()));
  for (int i = 0; i < gp.size(); ++i) std::printf("%.17g %.17g\n", gp[i], x[i]);
  std::printf("duration_toppra %.12g\n", Ttoppra);

  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
