#include "netrec/sim/mass_spring_net.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace netrec::sim::detail {

using Eigen::Vector3d;

MassSpringNet::MassSpringNet(std::vector<Vector3d> x_m, std::vector<double> mass_kg, std::vector<Tie> ties,
                             std::vector<Knot> tie_knots, const MaxwellArms& tie_arms)
    : x_(std::move(x_m)), m_(std::move(mass_kg)), ties_(std::move(ties)), tie_knots_(std::move(tie_knots)), tie_arms_(tie_arms) {
  if (!tie_knots_.empty() && tie_knots_.size() != ties_.size()) throw std::invalid_argument("one knot per tie, or none");
  if (tie_arms_.count < 0 || tie_arms_.count > MaxwellArms::kMaxArms) throw std::invalid_argument("Maxwell arm count out of range");
  const std::size_t nt = ties_.size();
  if (tie_arms_.count > 0) {
    tie_arm_force_m_.assign(static_cast<std::size_t>(tie_arms_.count) * nt, 0.0);
    tie_arm_ext_m_.assign(nt, 0.0);
  }
  for (auto* a : {&tie_len2_m2_, &tie_len_m_, &tie_e_m_, &tie_q_m_, &tie_s_npm_}) a->assign(nt, 0.0);
  tie_d_m_.assign(nt, Vector3d::Zero());
  tie_rest_m_.resize(nt);
  tie_k_npm_.resize(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    tie_rest_m_[i] = ties_[i].rest_m;
    tie_k_npm_[i] = ties_[i].k_npm;
  }
  const std::size_t n = x_.size();
  v_.assign(n, Vector3d::Zero());
  f_.assign(n, Vector3d::Zero());
  f_ext_.assign(n, Vector3d::Zero());
  w_.resize(n);
  for (std::size_t i = 0; i < n; ++i) w_[i] = m_[i] > 0 ? 1.0 / m_[i] : 0.0;
}

double MaxwellArms::instantaneous_ratio() const {
  double r = 1.0;
  for (int i = 0; i < count; ++i) r += stiffness_ratio[i];
  return r;
}

ArmStep::ArmStep(const MaxwellArms& law, double h) : count(law.count) {
  for (int i = 0; i < count; ++i) {
    const double tau = law.relaxation_s[i];
    decay[i] = std::exp(-h / tau);
    gain[i] = law.stiffness_ratio[i] * tau * -std::expm1(-h / tau) / h;
  }
}

double ArmState::advance(const ArmStep& s, double e) {
  if (!started) {
    extension_m = e;
    started = true;
  }
  const double de = e - extension_m;
  extension_m = e;
  double sum = 0.0;
  for (int i = 0; i < s.count; ++i) {
    force_m[i] = s.decay[i] * force_m[i] + s.gain[i] * de;
    sum += force_m[i];
  }
  return sum;
}

namespace {

// The tension of a pull-only element of backbone k at extension e (advancing its knot and arms):
// the backbone, the arms and the knot, never a push.
double element_tension(double k_npm, double e, Knot& knot, ArmState& arms, const ArmStep& step) {
  const double f_knot = knot.force_n(k_npm, e);  // a slack element's knots follow it
  const double q = arms.advance(step, std::max(e, 0.0));
  return e > 0 ? std::max(0.0, k_npm * (e + q) + f_knot) : 0.0;
}

}  // namespace

double Knot::force_n(double k_npm, double e) {
  if (friction_ratio <= 0) return 0.0;
  const double limit = friction_ratio * k_npm * std::max(e, 0.0);
  const double f = std::clamp(slip_k_npm * (e - slider_m), -limit, limit);
  slider_m = e - f / slip_k_npm;  // the slider slips to where the series spring carries f
  return f;
}

Vector3d MassSpringNet::hook_net_point(const HookTie& h) const {
  return h.weight[0] * x_[h.node[0]] + h.weight[1] * x_[h.node[1]] + h.weight[2] * x_[h.node[2]];
}

Vector3d MassSpringNet::hook_net_velocity(const HookTie& h) const {
  return h.weight[0] * v_[h.node[0]] + h.weight[1] * v_[h.node[1]] + h.weight[2] * v_[h.node[2]];
}

double MassSpringNet::omega_max_radps() const {
  if (omega_cache_ >= 0) return omega_cache_;
  // Gershgorin on M^-1/2 K M^-1/2 of the axial tie stiffness: row i <= sum_t k_t (w_i + sqrt(w_i w_j)).
  std::vector<double> row(x_.size(), 0.0);
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    const Tie& t = ties_[i];
    const double wa = w_[t.a], wb = w_[t.b], cross = std::sqrt(wa * wb);
    // The arms' instantaneous stiffness (an upper bound of their tangent over a sub-step, gain <=
    // g_i) and a sticking knot's series spring add to the backbone.
    const double k = t.k_npm * tie_arms_.instantaneous_ratio() + (tie_knots_.empty() ? 0.0 : tie_knots_[i].tangent_k_npm());
    row[t.a] += k * (wa + cross);
    row[t.b] += k * (wb + cross);
  }
  for (const Cord& c : cords_) row[c.node] += (c.k_npm * c.arms.instantaneous_ratio() + c.knot.tangent_k_npm()) * w_[c.node];  // the rigid end does not move
  for (const HookTie& h : hooks_) {
    if (!h.active) continue;
    double s = 0;
    for (int j = 0; j < 3; ++j) s += h.weight[j] * std::sqrt(w_[h.node[j]]);
    const double k = h.k_npm * h.arms.instantaneous_ratio() + h.knot.tangent_k_npm();
    for (int j = 0; j < 3; ++j) row[h.node[j]] += k * h.weight[j] * std::sqrt(w_[h.node[j]]) * s;
  }
  double lam = 0.0;
  for (double r : row) lam = std::max(lam, r);
  omega_cache_ = std::sqrt(lam);
  return omega_cache_;
}

int MassSpringNet::substeps_for(double h_s) const {
  // Symplectic Euler is stable for omega h < 2; omega_max h_sub <= 1 keeps half of that margin
  // (the geometric stiffness of taut ties, T / L, is well inside it). An arm whose tau is below
  // h_sub acts as an explicit dashpot of c = gain_i k h_sub; its term c w h_sub = gain_i (omega
  // h_sub)^2 is inside the same bound.
  return std::max(1, static_cast<int>(std::ceil(h_s * omega_max_radps())));
}

void MassSpringNet::prepare_arm_steps(double hs) {
  if (hs == arm_step_h_s_) return;
  tie_step_ = ArmStep(tie_arms_, hs);
  cord_steps_.clear();
  for (const Cord& c : cords_) cord_steps_.emplace_back(c.arms, hs);
  hook_steps_.clear();
  for (const HookTie& h : hooks_) hook_steps_.emplace_back(h.arms, hs);
  arm_step_h_s_ = hs;
}

double MassSpringNet::advance_tie_arms(std::size_t i, double e) {
  // ArmState::advance, term for term (the same bits).
  const std::size_t nt = ties_.size();
  const double de = e - tie_arm_ext_m_[i];
  tie_arm_ext_m_[i] = e;
  double sum = 0.0;
  for (int a = 0; a < tie_step_.count; ++a) {
    double& q = tie_arm_force_m_[static_cast<std::size_t>(a) * nt + i];
    q = tie_step_.decay[static_cast<std::size_t>(a)] * q + tie_step_.gain[static_cast<std::size_t>(a)] * de;
    sum += q;
  }
  return sum;
}

void MassSpringNet::tie_forces_with_knots() {
  // The knots' state machine is per tie and branchy: one scalar pass (hysteresis is off by default).
  const bool arms = !tie_arm_ext_m_.empty();
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    const Tie& t = ties_[i];
    const Vector3d d = x_[t.b] - x_[t.a];
    const double len = std::sqrt(d.squaredNorm()), e = len - t.rest_m;
    const double f_knot = tie_knots_[i].force_n(t.k_npm, e);
    if (arms && !tie_arms_started_) tie_arm_ext_m_[i] = std::max(e, 0.0);
    const double q = arms ? advance_tie_arms(i, std::max(e, 0.0)) : 0.0;
    if (e <= 0) continue;
    const double tension = std::max(0.0, t.k_npm * (e + q) + f_knot);
    const Vector3d fu = (tension / len) * d;
    f_[t.a] += fu;
    f_[t.b] -= fu;
  }
  tie_arms_started_ = true;
}

void MassSpringNet::tie_forces() {
  if (!tie_knots_.empty()) return tie_forces_with_knots();
  // Passes over all ties, each but the first and last over contiguous arrays (packed SIMD through
  // Eigen; sqrt and division are correctly rounded either way, so the bits are those of one scalar
  // loop doing the same operations per tie): gather, length and extension, arms, tension, scatter.
  using Eigen::ArrayXd;
  using Map = Eigen::Map<ArrayXd>;
  const auto nt = static_cast<Eigen::Index>(ties_.size());
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    tie_d_m_[i] = x_[ties_[i].b] - x_[ties_[i].a];
    tie_len2_m2_[i] = tie_d_m_[i].squaredNorm();
  }
  Map len2(tie_len2_m2_.data(), nt), len(tie_len_m_.data(), nt), e(tie_e_m_.data(), nt), q(tie_q_m_.data(), nt);
  len = len2.sqrt();
  e = len - Map(tie_rest_m_.data(), nt);
  const bool arms = !tie_arm_ext_m_.empty();
  Map s(tie_s_npm_.data(), nt);
  if (arms) {
    // The arms follow max(e, 0) (into len2's storage, done with); de goes into s's until the
    // tension replaces it.
    Map ep(tie_len2_m2_.data(), nt), ext(tie_arm_ext_m_.data(), nt);
    ep = e.max(0.0);  // as std::max(e, 0.0): e = len - rest is never -0 (x - x is +0) nor NaN
    if (!tie_arms_started_) ext = ep;
    tie_arms_started_ = true;
    s = ep - ext;
    ext = ep;
    q.setZero();
    for (int a = 0; a < tie_step_.count; ++a) {
      Map f(tie_arm_force_m_.data() + static_cast<Eigen::Index>(a) * nt, nt);
      f = tie_step_.decay[static_cast<std::size_t>(a)] * f + tie_step_.gain[static_cast<std::size_t>(a)] * s;
      q += f;
    }
    // T = max(0, k (e + q) + 0) as the scalar loop had it (its knot term, 0 here); per metre of d.
    s = (e > 0.0).select((Map(tie_k_npm_.data(), nt) * (e + q) + 0.0).max(0.0) / len, 0.0);
  } else {
    s = (e > 0.0).select((Map(tie_k_npm_.data(), nt) * e + 0.0).max(0.0) / len, 0.0);
  }
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    // Slack: no force. Without arms the scalar loop's early-out on len2 <= rest^2 is kept exactly
    // (len2 still holds it there: only the arms reuse its storage).
    const double rest = tie_rest_m_[i];
    if (tie_e_m_[i] <= 0 || (!arms && tie_len2_m2_[i] <= rest * rest)) continue;
    const Vector3d fu = tie_s_npm_[i] * tie_d_m_[i];
    f_[ties_[i].a] += fu;
    f_[ties_[i].b] -= fu;
  }
}

void MassSpringNet::element_forces(double t_in_step_s, double weight) {
  const std::size_t n = x_.size();
  for (std::size_t i = 0; i < n; ++i) f_[i] = f_ext_[i];
  tie_forces();
  for (std::size_t i = 0; i < cords_.size(); ++i) {
    Cord& c = cords_[i];
    const Vector3d d = x_[c.node] - (c.point_m + c.point_mps * t_in_step_s);
    const double len = d.norm();
    const double tension = element_tension(c.k_npm, len - c.rest_m, c.knot, c.arm_state, cord_steps_[i]);
    if (tension <= 0) continue;
    const Vector3d fu = (tension / len) * d;  // on the rigid point, toward the node
    f_[c.node] -= fu;
    c.mean_force_n += weight * fu;
    c.mean_tension_n += weight * tension;
  }
  for (std::size_t i = 0; i < hooks_.size(); ++i) {
    HookTie& h = hooks_[i];
    if (!h.active) continue;
    const Vector3d d = hook_net_point(h) - (h.point_m + h.point_mps * t_in_step_s);
    const double len = d.norm();
    const double tension = element_tension(h.k_npm, len - h.rest_m, h.knot, h.arm_state, hook_steps_[i]);
    if (tension <= 0) continue;
    const Vector3d fu = (tension / len) * d;  // on the rigid point, toward the net
    for (int j = 0; j < 3; ++j) f_[h.node[j]] -= h.weight[j] * fu;
    h.mean_force_n += weight * fu;
    h.mean_tension_n += weight * tension;
  }
}

void MassSpringNet::advance(double h_s, const Vector3d& g) {
  const int n = substeps_for(h_s);
  const double hs = h_s / n, weight = 1.0 / n;
  const std::size_t nn = x_.size();
  prepare_arm_steps(hs);
  for (Cord& c : cords_) {
    c.mean_force_n.setZero();
    c.mean_tension_n = 0.0;
  }
  for (HookTie& h : hooks_) {
    h.mean_force_n.setZero();
    h.mean_tension_n = 0.0;
  }
  for (int s = 0; s < n; ++s) {
    element_forces(s * hs, weight);  // then the kick, then the drift
    for (std::size_t i = 0; i < nn; ++i) v_[i] += (w_[i] * hs) * f_[i] + hs * g;
    for (std::size_t i = 0; i < nn; ++i) x_[i] += hs * v_[i];
  }
}

void MassSpringNet::boost(const Vector3d& dv) {
  for (auto& v : v_) v -= dv;
  for (Cord& c : cords_) c.point_mps -= dv;
  for (HookTie& h : hooks_) h.point_mps -= dv;
}

void MassSpringNet::shift(const Vector3d& dx) {
  for (auto& x : x_) x -= dx;
  for (Cord& c : cords_) c.point_m -= dx;
  for (HookTie& h : hooks_) h.point_m -= dx;
}

}  // namespace netrec::sim::detail
