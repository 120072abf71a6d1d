#include "netrec/sim/mass_spring_net.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace netrec::sim::detail {

using Eigen::Vector3d;

MassSpringNet::MassSpringNet(std::vector<Vector3d> x_m, std::vector<double> mass_kg, std::vector<Tie> ties,
                             std::vector<Knot> tie_knots, const MaxwellArms& tie_arms)
    : x_(std::move(x_m)), m_(std::move(mass_kg)), ties_(std::move(ties)), tie_knots_(std::move(tie_knots)), tie_arms_(tie_arms) {
  if (!tie_knots_.empty() && tie_knots_.size() != ties_.size()) throw std::invalid_argument("one knot per tie, or none");
  if (tie_arms_.count < 0 || tie_arms_.count > MaxwellArms::kMaxArms) throw std::invalid_argument("Maxwell arm count out of range");
  const std::size_t nt = ties_.size();
  tie_stride_ = nt + nt % 2;
  tie_a_.assign(tie_stride_, 0);
  tie_b_.assign(tie_stride_, 0);
  tie_rest_m_.assign(tie_stride_, 1.0);
  tie_k_npm_.assign(tie_stride_, 0.0);
  for (std::size_t i = 0; i < nt; ++i) {
    tie_a_[i] = ties_[i].a;
    tie_b_[i] = ties_[i].b;
    tie_rest_m_[i] = ties_[i].rest_m;
    tie_k_npm_[i] = ties_[i].k_npm;
  }
  if (tie_arms_.count > 0) {
    tie_arm_force_m_.assign(static_cast<std::size_t>(tie_arms_.count) * tie_stride_, 0.0);
    tie_arm_ext_m_.assign(tie_stride_, 0.0);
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
  for (std::size_t i = 0; i < leg_count_; ++i)  // as a cord: the rigid end does not move (a released leg adds 0)
    row[leg_node_[i]] += (leg_k_npm_[i] * tie_arms_.instantaneous_ratio() + (leg_knots_.empty() ? 0.0 : leg_knots_[i].tangent_k_npm())) * w_[leg_node_[i]];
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
  arm_step_h_s_ = hs;
}

namespace {

// The elements' arms in pairs (ties and legs): the two elements of a pair side by side, arm by
// arm, so the fused passes load and store both lanes of an arm at once. Arm a of element i:
inline std::size_t arm_index(std::size_t i, int a, int count) {
  return (i / 2) * 2 * static_cast<std::size_t>(count) + 2 * static_cast<std::size_t>(a) + (i & 1);
}

// Moves element i's arms to extension e_m (ArmState::advance, term for term: the same bits);
// returns their sum per unit k.
double advance_arms(const ArmStep& s, double* arm_force_m, double& arm_ext_m, std::size_t i, double e_m) {
  const double de = e_m - arm_ext_m;
  arm_ext_m = e_m;
  double sum = 0.0;
  for (int a = 0; a < s.count; ++a) {
    double& q = arm_force_m[arm_index(i, a, s.count)];
    q = s.decay[static_cast<std::size_t>(a)] * q + s.gain[static_cast<std::size_t>(a)] * de;
    sum += q;
  }
  return sum;
}

}  // namespace

void MassSpringNet::tie_forces_with_knots() {
  // The knots' state machine is per tie and branchy: one scalar pass (hysteresis is off by default).
  const bool arms = !tie_arm_ext_m_.empty();
  for (std::size_t i = 0; i < ties_.size(); ++i) {
    const Tie& t = ties_[i];
    const Vector3d d = x_[t.b] - x_[t.a];
    const double len = std::sqrt(d.squaredNorm()), e = len - t.rest_m;
    const double f_knot = tie_knots_[i].force_n(t.k_npm, e);
    if (arms && !tie_arms_started_) tie_arm_ext_m_[i] = std::max(e, 0.0);
    const double q = arms ? advance_arms(tie_step_, tie_arm_force_m_.data(), tie_arm_ext_m_[i], i, std::max(e, 0.0)) : 0.0;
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
  if (tie_arm_ext_m_.empty()) return tie_forces_fused<false>();
  tie_forces_fused<true>();
}

namespace {

#if defined(__SSE2__)
// tie_forces_fused() takes two ties at a time, lane 0 the first, lane 1 the second, in SSE2 (the
// x86-64 baseline). Each operation is the one a scalar loop over the ties does per tie, and
// sqrt and division are correctly rounded per lane, so the bits are those of that loop (the build
// has no FMA to contract a product into a sum).

// std::max(a, b) per lane, as Eigen's pmax has it: maxpd returns its second operand unless the
// first is greater.
inline __m128d max_pd(__m128d a, __m128d b) { return _mm_max_pd(b, a); }

// One tie's scatter, f_a += s d and f_b -= s d, component for component as Eigen's Vector3d
// arithmetic does it; d as its (x, y) pair and z, s in both lanes (N/m).
inline void scatter_tie(Vector3d& f_a_n, Vector3d& f_b_n, __m128d s_npm, __m128d d_xy_m, __m128d d_z_m) {
  const __m128d fu_xy = _mm_mul_pd(s_npm, d_xy_m), fu_z = _mm_mul_sd(s_npm, d_z_m);
  _mm_storeu_pd(f_a_n.data(), _mm_add_pd(_mm_loadu_pd(f_a_n.data()), fu_xy));
  _mm_store_sd(f_a_n.data() + 2, _mm_add_sd(_mm_load_sd(f_a_n.data() + 2), fu_z));
  _mm_storeu_pd(f_b_n.data(), _mm_sub_pd(_mm_loadu_pd(f_b_n.data()), fu_xy));
  _mm_store_sd(f_b_n.data() + 2, _mm_sub_sd(_mm_load_sd(f_b_n.data() + 2), fu_z));
}

// An ArmStep in both lanes, for the fused passes (count 0: no arms).
struct PairArmStep {
  int count = 0;
  __m128d decay[MaxwellArms::kMaxArms], gain[MaxwellArms::kMaxArms];
  PairArmStep(const ArmStep& s, int arm_count) : count(arm_count) {
    for (int a = 0; a < count; ++a) {
      decay[a] = _mm_set1_pd(s.decay[static_cast<std::size_t>(a)]);
      gain[a] = _mm_set1_pd(s.gain[static_cast<std::size_t>(a)]);
    }
  }
  // Pair i's arms (arm_index: arm a of both lanes side by side) moved by de_m (per lane) over one
  // sub-step; their sum per unit k, summed from 0 in arm order as ArmState::advance does.
  __m128d advance(double* arm_force_m, std::size_t i, __m128d de_m) const {
    double* pair_arms_m = arm_force_m + i * static_cast<std::size_t>(count);
    __m128d q_m = _mm_setzero_pd();
    for (int a = 0; a < count; ++a) {
      double* arm = pair_arms_m + 2 * a;
      const __m128d arm_m = _mm_add_pd(_mm_mul_pd(decay[a], _mm_loadu_pd(arm)), _mm_mul_pd(gain[a], de_m));
      _mm_storeu_pd(arm, arm_m);
      q_m = _mm_add_pd(q_m, arm_m);
    }
    return q_m;
  }
};

// Both lanes of d = x_b - x_a for the points (a0, b0) and (a1, b1): its x, y and z per lane, and
// each lane's (x, y) pair and z for its scatter.
struct PairDelta {
  __m128d d0_xy, d0_z, d1_xy, d1_z, dx, dy, dz;
};
inline PairDelta pair_delta(const Vector3d& a0, const Vector3d& b0, const Vector3d& a1, const Vector3d& b1) {
  PairDelta p;
  p.d0_xy = _mm_sub_pd(_mm_loadu_pd(b0.data()), _mm_loadu_pd(a0.data()));
  p.d0_z = _mm_sub_sd(_mm_load_sd(b0.data() + 2), _mm_load_sd(a0.data() + 2));
  p.d1_xy = _mm_sub_pd(_mm_loadu_pd(b1.data()), _mm_loadu_pd(a1.data()));
  p.d1_z = _mm_sub_sd(_mm_load_sd(b1.data() + 2), _mm_load_sd(a1.data() + 2));
  p.dx = _mm_unpacklo_pd(p.d0_xy, p.d1_xy);
  p.dy = _mm_unpackhi_pd(p.d0_xy, p.d1_xy);
  p.dz = _mm_unpacklo_pd(p.d0_z, p.d1_z);
  return p;
}

// A leg's pull, as the scalar loop has it: f_node -= fu, mean_force += weight fu, mean_tension +=
// weight T, with fu = s d (s in both lanes, weighted_n = weight T in lane 0).
inline void pull_leg(Vector3d& f_node_n, Vector3d& mean_force_n, double& mean_tension_n, __m128d s_npm, __m128d d_xy_m,
                     __m128d d_z_m, __m128d weight, __m128d weighted_n) {
  const __m128d fu_xy = _mm_mul_pd(s_npm, d_xy_m), fu_z = _mm_mul_sd(s_npm, d_z_m);
  _mm_storeu_pd(f_node_n.data(), _mm_sub_pd(_mm_loadu_pd(f_node_n.data()), fu_xy));
  _mm_store_sd(f_node_n.data() + 2, _mm_sub_sd(_mm_load_sd(f_node_n.data() + 2), fu_z));
  _mm_storeu_pd(mean_force_n.data(), _mm_add_pd(_mm_loadu_pd(mean_force_n.data()), _mm_mul_pd(weight, fu_xy)));
  _mm_store_sd(mean_force_n.data() + 2, _mm_add_sd(_mm_load_sd(mean_force_n.data() + 2), _mm_mul_sd(weight, fu_z)));
  _mm_store_sd(&mean_tension_n, _mm_add_sd(_mm_load_sd(&mean_tension_n), weighted_n));
}

// |d|^2 summed as Eigen's Vector3d::squaredNorm does it: (x^2 + y^2) + z^2.
inline __m128d squared_norm(const PairDelta& p) {
  return _mm_add_pd(_mm_add_pd(_mm_mul_pd(p.dx, p.dx), _mm_mul_pd(p.dy, p.dy)), _mm_mul_pd(p.dz, p.dz));
}
#endif

}  // namespace

template <bool kArms>
void MassSpringNet::tie_forces_fused() {
  // One pass over the ties, gather to scatter, with no scratch arrays: d = x_b - x_a, its length,
  // the extension e, the arms (following max(e, 0)), T = max(0, k (e + q) + 0) (the scalar
  // loop's knot term, 0 here) and f_a += (T / L) d, f_b -= (T / L) d in tie order, so every node
  // sums its ties' forces in the order it always did.
  const Vector3d* x = x_.data();
  Vector3d* f = f_.data();
  const std::uint32_t *node_a = tie_a_.data(), *node_b = tie_b_.data();
  const double *rest_m = tie_rest_m_.data(), *k_npm = tie_k_npm_.data();
  double *arm_force_m = tie_arm_force_m_.data(), *arm_ext_m = tie_arm_ext_m_.data();
  const std::size_t stride = tie_stride_;
  // Until the arms have started they start where they are (de = 0, as ext = e before de = e - ext).
  const bool started = tie_arms_started_;
  if (kArms) tie_arms_started_ = true;
#if defined(__SSE2__)
  const PairArmStep arms(tie_step_, kArms ? tie_step_.count : 0);
  const __m128d zero = _mm_setzero_pd();
  for (std::size_t i = 0; i < stride; i += 2) {
    const PairDelta d = pair_delta(x[node_a[i]], x[node_b[i]], x[node_a[i + 1]], x[node_b[i + 1]]);
    const __m128d len2_m2 = squared_norm(d);
    const __m128d len_m = _mm_sqrt_pd(len2_m2), rest = _mm_loadu_pd(rest_m + i);
    const __m128d e_m = _mm_sub_pd(len_m, rest);
    __m128d stretch_m = e_m;  // e + q
    if constexpr (kArms) {
      const __m128d ep_m = max_pd(e_m, zero);  // e = len - rest is never -0 (x - x is +0)
      const __m128d de_m = _mm_sub_pd(ep_m, started ? _mm_loadu_pd(arm_ext_m + i) : ep_m);
      _mm_storeu_pd(arm_ext_m + i, ep_m);
      stretch_m = _mm_add_pd(e_m, arms.advance(arm_force_m, i, de_m));
    }
    // Tension per metre of d; 0 unless e > 0. (A padding tie, node 0 to itself, divides 0 by 0
    // here and is masked like any slack tie.)
    const __m128d tension_n = max_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(k_npm + i), stretch_m), zero), zero);
    const __m128d s_npm = _mm_and_pd(_mm_cmpgt_pd(e_m, zero), _mm_div_pd(tension_n, len_m));
    // The scalar loop skipped a tie with e <= 0 and, without arms, one with len2 <= rest^2.
    int taut = _mm_movemask_pd(_mm_cmpnle_pd(e_m, zero));
    if constexpr (!kArms) taut &= _mm_movemask_pd(_mm_cmpnle_pd(len2_m2, _mm_mul_pd(rest, rest)));
    if (taut & 1) scatter_tie(f[node_a[i]], f[node_b[i]], _mm_unpacklo_pd(s_npm, s_npm), d.d0_xy, d.d0_z);
    if (taut & 2) scatter_tie(f[node_a[i + 1]], f[node_b[i + 1]], _mm_unpackhi_pd(s_npm, s_npm), d.d1_xy, d.d1_z);
  }
#else
  // The same operations one tie at a time.
  for (std::size_t i = 0; i < stride; ++i) {
    const Vector3d d = x[node_b[i]] - x[node_a[i]];
    const double len2 = d.squaredNorm(), len = std::sqrt(len2), e = len - rest_m[i];
    double stretch = e;
    if constexpr (kArms) {
      const double ep = std::max(e, 0.0);
      if (!started) arm_ext_m[i] = ep;
      stretch = e + advance_arms(tie_step_, arm_force_m, arm_ext_m[i], i, ep);
    }
    if (e <= 0 || (!kArms && len2 <= rest_m[i] * rest_m[i])) continue;
    const Vector3d fu = (std::max(k_npm[i] * stretch + 0.0, 0.0) / len) * d;
    f[node_a[i]] += fu;
    f[node_b[i]] -= fu;
  }
#endif
}

namespace {

// A cord, a pull-only element from net node x_node to a rigid point moving on its line through
// the step: its force on the node, and its step means (weighted per sub-step).
void pull_cord(Cord& c, const Vector3d& x_node, Vector3d& f_node, double t_in_step_s, double weight, const ArmStep& step) {
  const Vector3d d = x_node - (c.point_m + c.point_mps * t_in_step_s);
  const double len = d.norm();
  const double tension = element_tension(c.k_npm, len - c.rest_m, c.knot, c.arm_state, step);
  if (tension <= 0) return;
  const Vector3d fu = (tension / len) * d;  // on the rigid point, toward the node
  f_node -= fu;
  c.mean_force_n += weight * fu;
  c.mean_tension_n += weight * tension;
}

// Below this |d|^2 a leg of rest L is slack beyond rounding: sqrt(|d|^2) < L however |d|^2 and
// L^2 were rounded (a relative margin a million times the rounding's).
constexpr double slack_len2_of(double rest_m) { return rest_m * rest_m * (1.0 - 1e-9); }
constexpr double kPaddingLegRestM = 1.0;  // a padding leg: node 0 to hook 0, k = 0

}  // namespace

void MassSpringNet::append_leg_pair(bool knots) {
  // Two slots: the next leg and a padding leg (k = 0 never pulls) until a leg takes it.
  const std::size_t n = leg_node_.size() + 2;
  leg_node_.resize(n, 0);
  leg_hook_.resize(n, 0);
  leg_rest_m_.resize(n, kPaddingLegRestM);
  leg_k_npm_.resize(n, 0.0);
  leg_arm_force_m_.resize(n * static_cast<std::size_t>(tie_arms_.count), 0.0);
  leg_arm_ext_m_.resize(n, 0.0);
  leg_slack_len2_m2_.resize(n, slack_len2_of(kPaddingLegRestM));
  leg_pair_untouched_.push_back(1);
  leg_mean_force_n_.resize(n, Vector3d::Zero());
  leg_mean_tension_n_.resize(n, 0.0);
  if (knots) leg_knots_.resize(n, Knot{});
}

std::size_t MassSpringNet::add_hook(const Vector3d& point_m, const Vector3d& point_mps, std::span<const HookLeg> legs) {
  const std::size_t hook = hook_count();
  hook_point_m_.push_back(point_m);
  hook_point_mps_.push_back(point_mps);
  hook_point_now_m_.push_back(point_m);
  hook_first_leg_.push_back(static_cast<std::uint32_t>(leg_count_));
  // The knots: none until a leg has friction, then one per slot.
  const bool knots = !leg_knots_.empty() ||
                     std::any_of(legs.begin(), legs.end(), [](const HookLeg& l) { return l.knot.friction_ratio > 0; });
  if (knots) leg_knots_.resize(leg_node_.size(), Knot{});
  const int arm_count = tie_arms_.count;
  for (const HookLeg& leg : legs) {
    const std::size_t i = leg_count_++;
    if (i == leg_node_.size()) append_leg_pair(knots);
    leg_node_[i] = leg.node;
    leg_hook_[i] = static_cast<std::uint32_t>(hook);
    leg_rest_m_[i] = leg.rest_m;
    leg_slack_len2_m2_[i] = slack_len2_of(leg.rest_m);
    leg_k_npm_[i] = leg.k_npm;
    for (int a = 0; a < arm_count; ++a) leg_arm_force_m_[arm_index(i, a, arm_count)] = 0.0;  // the padding's
    if (knots) leg_knots_[i] = leg.knot;
  }
  omega_cache_ = -1.0;
  return hook;
}

void MassSpringNet::move_hook(std::size_t hook, const Vector3d& point_m, const Vector3d& point_mps) {
  hook_point_m_[hook] = point_m;
  hook_point_mps_[hook] = point_mps;
}

std::size_t MassSpringNet::legs_end(std::size_t hook) const {
  return hook + 1 < hook_count() ? hook_first_leg_[hook + 1] : leg_count_;
}

void MassSpringNet::release_hook(std::size_t hook) {
  // Its legs become the padding's kind, elements that never pull and add nothing to the bound.
  for (std::size_t i = hook_first_leg_[hook]; i < legs_end(hook); ++i) {
    leg_k_npm_[i] = 0.0;
    if (!leg_knots_.empty()) leg_knots_[i] = Knot{};
  }
  omega_cache_ = -1.0;
}

Vector3d MassSpringNet::hook_mean_force_n(std::size_t hook) const {
  Vector3d f = Vector3d::Zero();
  for (std::size_t i = hook_first_leg_[hook]; i < legs_end(hook); ++i) f += leg_mean_force_n_[i];
  return f;
}

double MassSpringNet::leg_mean_tension_n(std::size_t hook, std::size_t leg) const {
  return leg_mean_tension_n_[hook_first_leg_[hook] + leg];
}

void MassSpringNet::start_new_legs() {
  // A leg's arms start relaxed at its extension where it is first advanced (as an ArmState's).
  for (std::size_t i = legs_started_; i < leg_count_; ++i) {
    const Vector3d d = x_[leg_node_[i]] - hook_point_now_m_[leg_hook_[i]];
    leg_arm_ext_m_[i] = std::max(std::sqrt(d.squaredNorm()) - leg_rest_m_[i], 0.0);
  }
  // Their pairs are untouched while every arm and extension in them is exactly +0 (a new leg's
  // arms are; the padding leg it replaced may have moved its own).
  const int arm_count = tie_arms_.count;
  auto is_plus_zero = [](double v) { return v == 0.0 && !std::signbit(v); };
  for (std::size_t pair = legs_started_ / 2; pair < leg_pair_untouched_.size(); ++pair) {
    bool zero = is_plus_zero(leg_arm_ext_m_[2 * pair]) && is_plus_zero(leg_arm_ext_m_[2 * pair + 1]);
    for (int a = 0; a < arm_count; ++a)
      for (std::size_t lane = 0; lane < 2; ++lane) zero = zero && is_plus_zero(leg_arm_force_m_[arm_index(2 * pair + lane, a, arm_count)]);
    leg_pair_untouched_[pair] = zero ? 1 : 0;
  }
  legs_started_ = leg_count_;
}

void MassSpringNet::leg_forces(double t_in_step_s, double weight) {
  if (leg_count_ == 0) return;
  for (std::size_t h = 0; h < hook_count(); ++h) hook_point_now_m_[h] = hook_point_m_[h] + hook_point_mps_[h] * t_in_step_s;
  if (legs_started_ < leg_count_) start_new_legs();
  if (!leg_knots_.empty()) return leg_forces_with_knots(weight);
  leg_forces_fused(weight);
}

void MassSpringNet::leg_forces_with_knots(double weight) {
  // As tie_forces_with_knots: the knots' state machine per leg, one scalar pass.
  for (std::size_t i = 0; i < leg_count_; ++i) {
    const Vector3d d = x_[leg_node_[i]] - hook_point_now_m_[leg_hook_[i]];
    const double len = d.norm(), e = len - leg_rest_m_[i];
    const double f_knot = leg_knots_[i].force_n(leg_k_npm_[i], e);  // a slack leg's knots follow it
    const double q = advance_arms(tie_step_, leg_arm_force_m_.data(), leg_arm_ext_m_[i], i, std::max(e, 0.0));
    const double tension = e > 0 ? std::max(0.0, leg_k_npm_[i] * (e + q) + f_knot) : 0.0;
    if (tension <= 0) continue;
    const Vector3d fu = (tension / len) * d;  // on the rigid point, toward the node
    f_[leg_node_[i]] -= fu;
    leg_mean_force_n_[i] += weight * fu;
    leg_mean_tension_n_[i] += weight * tension;
  }
}

void MassSpringNet::leg_forces_fused(double weight) {
  // The ties' fused pass for an element from a rigid point (a = the hook's point now) to a node
  // (b): d = x_node - p, the twine's arms, T = max(0, k (e + q) + 0) while e > 0, and
  // f_node -= (T / L) d with the step means, in leg order.
  const Vector3d* x = x_.data();
  const Vector3d* p = hook_point_now_m_.data();
  Vector3d* f = f_.data();
  const std::uint32_t *node = leg_node_.data(), *hook = leg_hook_.data();
  const double *rest_m = leg_rest_m_.data(), *k_npm = leg_k_npm_.data();
  double *arm_force_m = leg_arm_force_m_.data(), *arm_ext_m = leg_arm_ext_m_.data();
  Vector3d* mean_force_n = leg_mean_force_n_.data();
  double* mean_tension_n = leg_mean_tension_n_.data();
  const std::size_t slots = leg_node_.size();
  char* untouched = leg_pair_untouched_.data();
  const double* slack_len2_m2 = leg_slack_len2_m2_.data();
#if defined(__SSE2__)
  const PairArmStep arms(tie_step_, tie_step_.count);
  const __m128d zero = _mm_setzero_pd(), weight_2 = _mm_set1_pd(weight);
  for (std::size_t i = 0; i < slots; i += 2) {
    const PairDelta d = pair_delta(p[hook[i]], x[node[i]], p[hook[i + 1]], x[node[i + 1]]);
    const __m128d len2_m2 = squared_norm(d);
    // Two legs that have never been taut (arms and extension exactly +0) and are slack beyond
    // rounding: their update is the identity (ext = max(e, 0) = +0, de = +0, q = +0, no pull).
    if (untouched[i / 2]) {
      if (_mm_movemask_pd(_mm_cmplt_pd(len2_m2, _mm_loadu_pd(slack_len2_m2 + i))) == 3) continue;
      untouched[i / 2] = 0;
    }
    const __m128d len_m = _mm_sqrt_pd(len2_m2), e_m = _mm_sub_pd(len_m, _mm_loadu_pd(rest_m + i));
    const __m128d ep_m = max_pd(e_m, zero);
    const __m128d de_m = _mm_sub_pd(ep_m, _mm_loadu_pd(arm_ext_m + i));
    _mm_storeu_pd(arm_ext_m + i, ep_m);
    const __m128d q_m = arms.advance(arm_force_m, i, de_m);
    const __m128d tension_n = max_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(k_npm + i), _mm_add_pd(e_m, q_m)), zero), zero);
    // The scalar loop pulled while e > 0 and T > 0 (a released leg and the padding have k = 0).
    const int pulls = _mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(e_m, zero), _mm_cmpgt_pd(tension_n, zero)));
    if (pulls == 0) continue;
    const __m128d s_npm = _mm_div_pd(tension_n, len_m), weighted_n = _mm_mul_pd(weight_2, tension_n);
    if (pulls & 1)
      pull_leg(f[node[i]], mean_force_n[i], mean_tension_n[i], _mm_unpacklo_pd(s_npm, s_npm), d.d0_xy, d.d0_z, weight_2, weighted_n);
    if (pulls & 2)
      pull_leg(f[node[i + 1]], mean_force_n[i + 1], mean_tension_n[i + 1], _mm_unpackhi_pd(s_npm, s_npm), d.d1_xy, d.d1_z,
               weight_2, _mm_unpackhi_pd(weighted_n, weighted_n));
  }
#else
  // The same operations one leg at a time.
  for (std::size_t i = 0; i < slots; ++i) {
    const Vector3d d = x[node[i]] - p[hook[i]];
    if (untouched[i / 2]) {  // as above, per pair
      const Vector3d d_other = x[node[i ^ 1u]] - p[hook[i ^ 1u]];
      if (d.squaredNorm() < slack_len2_m2[i] && d_other.squaredNorm() < slack_len2_m2[i ^ 1u]) continue;
      untouched[i / 2] = 0;
    }
    const double len = std::sqrt(d.squaredNorm()), e = len - rest_m[i];
    const double q = advance_arms(tie_step_, arm_force_m, arm_ext_m[i], i, std::max(e, 0.0));
    const double tension = std::max(k_npm[i] * (e + q) + 0.0, 0.0);
    if (e <= 0 || tension <= 0) continue;
    const Vector3d fu = (tension / len) * d;
    f[node[i]] -= fu;
    mean_force_n[i] += weight * fu;
    mean_tension_n[i] += weight * tension;
  }
#endif
}

void MassSpringNet::element_forces(double t_in_step_s, double weight) {
  tie_forces();
  for (std::size_t i = 0; i < cords_.size(); ++i) {
    Cord& c = cords_[i];
    pull_cord(c, x_[c.node], f_[c.node], t_in_step_s, weight, cord_steps_[i]);
  }
  leg_forces(t_in_step_s, weight);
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
  std::fill(leg_mean_force_n_.begin(), leg_mean_force_n_.end(), Vector3d::Zero());
  std::fill(leg_mean_tension_n_.begin(), leg_mean_tension_n_.end(), 0.0);
  const Vector3d g_hs_mps = hs * g;
  f_ = f_ext_;
  for (int s = 0; s < n; ++s) {
    element_forces(s * hs, weight);
    // The kick, then the drift with the kicked velocity, node by node in one pass (each node's
    // update reads only its own force and velocity, so this is the two loops' arithmetic); the
    // node's force then starts over from the external force for the next sub-step.
    // (Through local pointers: Eigen's packet stores may alias anything, members included.)
    Vector3d *x = x_.data(), *v = v_.data(), *f = f_.data();
    const Vector3d* f_ext = f_ext_.data();
    const double* w = w_.data();
    for (std::size_t i = 0; i < nn; ++i) {
      v[i] += (w[i] * hs) * f[i] + g_hs_mps;
      x[i] += hs * v[i];
      f[i] = f_ext[i];
    }
  }
}

void MassSpringNet::boost(const Vector3d& dv) {
  for (auto& v : v_) v -= dv;
  for (Cord& c : cords_) c.point_mps -= dv;
  for (auto& v : hook_point_mps_) v -= dv;
}

void MassSpringNet::shift(const Vector3d& dx) {
  for (auto& x : x_) x -= dx;
  for (Cord& c : cords_) c.point_m -= dx;
  for (auto& p : hook_point_m_) p -= dx;
}

}  // namespace netrec::sim::detail
