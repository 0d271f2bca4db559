#include "trajsim/sim/body_kinematics.hpp"

#include <algorithm>

namespace trajsim::sim {

bool body_kinematics_applies(const mjModel* m) {
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) return false;
  }
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body_mocapid[b] >= 0) return false;
  }
  return true;
}

void body_kinematics(const mjModel* m, mjData* d, Frames frames) {
  if (!body_kinematics_applies(m)) {
    mj_kinematics(m, d);
    return;
  }
  // the world body: at the origin, unrotated
  mju_zero3(d->xpos);
  mju_unit4(d->xquat);
  mju_zero3(d->xipos);
  mju_zero(d->xmat, 9);
  mju_zero(d->ximat, 9);
  d->xmat[0] = d->xmat[4] = d->xmat[8] = 1;
  d->ximat[0] = d->ximat[4] = d->ximat[8] = 1;

  // bodies in tree order: a parent always comes before its children
  for (int b = 1; b < m->nbody; ++b) {
    const int parent = m->body_parentid[b];
    mjtNum pos[3], quat[4];
    // the body frame fixed in its parent's
    mju_rotVecMat(pos, m->body_pos + 3 * b, d->xmat + 9 * parent);
    mju_addTo3(pos, d->xpos + 3 * parent);
    mju_mulQuat(quat, d->xquat + 4 * parent, m->body_quat + 4 * b);

    // then its joints, in order, each about (or along) its axis through its anchor
    for (int k = 0; k < m->body_jntnum[b]; ++k) {
      const int j = m->body_jntadr[b] + k;
      const int adr = m->jnt_qposadr[j];
      mjtNum axis[3], anchor[3];
      mju_rotVecQuat(axis, m->jnt_axis + 3 * j, quat);
      mju_rotVecQuat(anchor, m->jnt_pos + 3 * j, quat);
      mju_addTo3(anchor, pos);
      if (frames == Frames::dynamics) {
        std::copy_n(axis, 3, d->xaxis + 3 * j);
        std::copy_n(anchor, 3, d->xanchor + 3 * j);
      }
      const mjtNum displacement = d->qpos[adr] - m->qpos0[adr];
      if (m->jnt_type[j] == mjJNT_SLIDE) {
        mju_addToScl3(pos, axis, displacement);
      } else {  // hinge: rotate about the anchor, which stays where it is
        mjtNum local[4], offset[3];
        mju_axisAngle2Quat(local, m->jnt_axis + 3 * j, displacement);
        mju_mulQuat(quat, quat, local);
        mju_rotVecQuat(offset, m->jnt_pos + 3 * j, quat);
        mju_sub3(pos, anchor, offset);
      }
    }
    mju_normalize4(quat);
    std::copy_n(quat, 4, d->xquat + 4 * b);
    std::copy_n(pos, 3, d->xpos + 3 * b);
    mju_quat2Mat(d->xmat + 9 * b, quat);

    if (frames != Frames::dynamics) continue;
    // the inertial frame
    mju_rotVecMat(d->xipos + 3 * b, m->body_ipos + 3 * b, d->xmat + 9 * b);
    mju_addTo3(d->xipos + 3 * b, d->xpos + 3 * b);
    mju_mulQuat(quat, d->xquat + 4 * b, m->body_iquat + 4 * b);
    mju_quat2Mat(d->ximat + 9 * b, quat);
  }

  // sites: positions only
  for (int s = 0; s < m->nsite; ++s) {
    const int b = m->site_bodyid[s];
    mju_rotVecMat(d->site_xpos + 3 * s, m->site_pos + 3 * s, d->xmat + 9 * b);
    mju_addTo3(d->site_xpos + 3 * s, d->xpos + 3 * b);
  }
}

}  // namespace trajsim::sim
