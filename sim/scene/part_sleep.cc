#include "sim/scene/part_sleep.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace binpick::sim {
namespace {

// True for a body that can move: it or an ancestor has a joint or is a mocap body.
bool IsDynamic(const mjModel& m, int body) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    if (m.body_jntnum[b] > 0 || m.body_mocapid[b] >= 0) return true;
  }
  return false;
}

}  // namespace

PartSleep::PartSleep(mjModel* model, std::vector<int> part_bodies, PartSleepDef def)
    : m_(model), def_(def), part_of_body_(static_cast<size_t>(model->nbody), -1) {
  int used = 0;
  for (int g = 0; g < m_->ngeom; ++g) used |= m_->geom_contype[g] | m_->geom_conaffinity[g];
  for (int i = 0; i < 31 && bit_ == 0; ++i) {
    if ((used & (1 << i)) == 0) bit_ = 1 << i;
  }
  if (bit_ == 0) {
    throw std::invalid_argument(
        "part sleep: every contype/conaffinity bit is used by some geom; none is left to "
        "switch sleeping parts to");
  }
  for (int b : part_bodies) {
    if (b <= 0 || b >= m_->nbody) {
      throw std::invalid_argument("part sleep: body " + std::to_string(b) +
                                  " is not a body of the model");
    }
    const int j = m_->body_jntadr[b];
    if (m_->body_jntnum[b] != 1 || m_->jnt_type[j] != mjJNT_FREE) continue;
    Part p;
    p.body = b;
    p.qpos = m_->jnt_qposadr[j];
    p.dof = m_->jnt_dofadr[j];
    part_of_body_[static_cast<size_t>(b)] = static_cast<int>(parts_.size());
    parts_.push_back(p);
  }
  wakes_.assign(static_cast<size_t>(m_->nbody), false);
  for (int b = 1; b < m_->nbody; ++b) {
    wakes_[static_cast<size_t>(b)] = part_of_body_[static_cast<size_t>(b)] < 0 && IsDynamic(*m_, b);
  }
  saved_contype_.assign(m_->geom_contype, m_->geom_contype + m_->ngeom);
  saved_conaffinity_.assign(m_->geom_conaffinity, m_->geom_conaffinity + m_->ngeom);
}

PartSleep::~PartSleep() { End(); }

void PartSleep::Begin() {
  End();
  // Awake parts and the gripper also carry the bit in contype: the only pairs it adds are
  // with sleeping geoms, whose conaffinity is the bit alone.
  for (int g = 0; g < m_->ngeom; ++g) {
    const auto body = static_cast<size_t>(m_->geom_bodyid[g]);
    if (Collides(g) && (part_of_body_[body] >= 0 || wakes_[body])) m_->geom_contype[g] |= bit_;
  }
  for (Part& p : parts_) {
    p.asleep = false;
    p.rest_steps = 0;
  }
  part_steps_ = asleep_steps_ = 0;
  active_ = true;
}

void PartSleep::End() {
  if (!active_) return;
  std::copy(saved_contype_.begin(), saved_contype_.end(), m_->geom_contype);
  std::copy(saved_conaffinity_.begin(), saved_conaffinity_.end(), m_->geom_conaffinity);
  for (Part& p : parts_) p.asleep = false;
  active_ = false;
}

bool PartSleep::Collides(int g) const {
  const auto i = static_cast<size_t>(g);
  return (saved_contype_[i] | saved_conaffinity_[i]) != 0;
}

bool PartSleep::AtRest(const Part& p, const mjData& d) const {
  const mjtNum* v = d.qvel + p.dof;  // free joint: linear (world), then angular (local).
  return std::hypot(v[0], v[1], v[2]) < def_.rest_speed &&
         std::hypot(v[3], v[4], v[5]) < def_.rest_angular_speed;
}

void PartSleep::Sleep(Part& p, mjData* d) {
  std::copy(d->qpos + p.qpos, d->qpos + p.qpos + 7, p.pose);
  for (int g = m_->body_geomadr[p.body], e = g + m_->body_geomnum[p.body]; g < e; ++g) {
    if (!Collides(g)) continue;
    m_->geom_contype[g] = 0;
    m_->geom_conaffinity[g] = bit_;
  }
  p.asleep = true;
}

void PartSleep::Wake(Part& p) {
  for (int g = m_->body_geomadr[p.body], e = g + m_->body_geomnum[p.body]; g < e; ++g) {
    if (!Collides(g)) continue;
    const auto i = static_cast<size_t>(g);
    m_->geom_contype[g] = saved_contype_[i] | bit_;
    m_->geom_conaffinity[g] = saved_conaffinity_[i];
  }
  p.asleep = false;
  p.rest_steps = 0;
}

void PartSleep::AfterStep(mjData* d) {
  if (!active_) return;
  // Sleeping parts keep their pose: the step moved them (gravity, pushes of awake parts).
  for (const Part& p : parts_) {
    if (!p.asleep) continue;
    std::copy(p.pose, p.pose + 7, d->qpos + p.qpos);
    std::fill(d->qvel + p.dof, d->qvel + p.dof + 6, 0.0);
  }
  // Disturbed: touched by the gripper, or by an awake part that moves.
  std::vector<bool>& moving = moving_;
  std::vector<bool>& disturbed = disturbed_;
  moving.assign(parts_.size(), false);
  disturbed.assign(parts_.size(), false);
  for (size_t i = 0; i < parts_.size(); ++i) {
    moving[i] = !parts_[i].asleep && !AtRest(parts_[i], *d);
  }
  const auto touch = [&](int body, int other) {
    const int i = part_of_body_[static_cast<size_t>(body)];
    if (i < 0) return;
    const int j = part_of_body_[static_cast<size_t>(other)];
    if (wakes_[static_cast<size_t>(other)] || (j >= 0 && moving[static_cast<size_t>(j)])) {
      disturbed[static_cast<size_t>(i)] = true;
    }
  };
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m_->geom_bodyid[d->contact[c].geom1];
    const int b2 = m_->geom_bodyid[d->contact[c].geom2];
    touch(b1, b2);
    touch(b2, b1);
  }
  const int sleep_steps = static_cast<int>(std::ceil(def_.time_to_sleep / m_->opt.timestep));
  for (size_t i = 0; i < parts_.size(); ++i) {
    Part& p = parts_[i];
    if (p.asleep) {
      if (disturbed[i]) Wake(p);
    } else if (disturbed[i] || moving[i]) {
      p.rest_steps = 0;
    } else if (++p.rest_steps >= sleep_steps) {
      Sleep(p, d);
    }
    if (p.asleep) ++asleep_steps_;
  }
  part_steps_ += static_cast<long>(parts_.size());
}

bool PartSleep::Asleep(int body) const {
  if (body < 0 || body >= static_cast<int>(part_of_body_.size())) return false;
  const int i = part_of_body_[static_cast<size_t>(body)];
  return i >= 0 && parts_[static_cast<size_t>(i)].asleep;
}

int PartSleep::NumAsleep() const {
  int n = 0;
  for (const Part& p : parts_) n += p.asleep ? 1 : 0;
  return n;
}

double PartSleep::AsleepFraction() const {
  return part_steps_ > 0 ? static_cast<double>(asleep_steps_) / static_cast<double>(part_steps_)
                         : 0.0;
}

}  // namespace binpick::sim
