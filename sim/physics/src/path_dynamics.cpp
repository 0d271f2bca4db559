#include "trajsim/physics/path_dynamics.hpp"

#include <algorithm>

namespace trajsim::sim {

RobotPathDynamics::RobotPathDynamics(const Robot& robot) : joints_(robot.joints()) {
  model_ = mj_copyModel(nullptr, robot.model());
  model_->opt.disableflags |= mjDSBL_PASSIVE | mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  data_.reset(mj_makeData(model_));
}

RobotPathDynamics::~RobotPathDynamics() {
  data_.reset();
  mj_deleteModel(model_);
}

void RobotPathDynamics::set_point(const double* q) {
  mjData* d = data_.get();
  std::copy(model_->qpos0, model_->qpos0 + model_->nq, d->qpos);
  std::fill(d->qvel, d->qvel + model_->nv, 0.0);
  std::fill(d->qacc, d->qacc + model_->nv, 0.0);
  for (std::size_t j = 0; j < joints_.size(); ++j) d->qpos[joints_[j].qpos_adr] = q[j];
}

void RobotPathDynamics::coefficients(const double* q, const double* dq, const double* ddq, double* a, double* b,
                                     double* c) {
  mjData* d = data_.get();
  const std::size_t n = joints_.size();
  set_point(q);
  mj_inverse(model_, d);  // at rest: g(q)
  for (std::size_t j = 0; j < n; ++j) c[j] = d->qfrc_inverse[joints_[j].dof_adr];
  // qacc = q', qvel still 0: M q' + g (position and velocity stages as before)
  for (std::size_t j = 0; j < n; ++j) d->qacc[joints_[j].dof_adr] = dq[j];
  mj_inverseSkip(model_, d, mjSTAGE_VEL, 1);
  for (std::size_t j = 0; j < n; ++j) a[j] = d->qfrc_inverse[joints_[j].dof_adr] - c[j];
  // qvel = q', qacc = q'': M q'' + C(q, q') q' + g (the position stage as before)
  for (std::size_t j = 0; j < n; ++j) {
    d->qvel[joints_[j].dof_adr] = dq[j];
    d->qacc[joints_[j].dof_adr] = ddq[j];
  }
  mj_inverseSkip(model_, d, mjSTAGE_POS, 1);
  for (std::size_t j = 0; j < n; ++j) b[j] = d->qfrc_inverse[joints_[j].dof_adr] - c[j];
}

void RobotPathDynamics::torque(const double* q, const double* qd, const double* qdd, double* tau) {
  mjData* d = data_.get();
  set_point(q);
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    d->qvel[joints_[j].dof_adr] = qd[j];
    d->qacc[joints_[j].dof_adr] = qdd[j];
  }
  mj_inverse(model_, d);
  for (std::size_t j = 0; j < joints_.size(); ++j) tau[j] = d->qfrc_inverse[joints_[j].dof_adr];
}

}  // namespace trajsim::sim
