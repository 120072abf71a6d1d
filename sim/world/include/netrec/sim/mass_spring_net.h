// The net as a lumped mass–spring system whose stiffness comes from the material (docs/SIMULATOR.md,
// "Net"): nodes carry the twine's mass by tributary area, ties are pull-only viscoelastic strips
// of twine (backbone k = EA_strip / L_tie plus the material's Maxwell arms), cords are ties from a
// node to a moving rigid point, and hooks are ties from a moving rigid point to the net (the
// world's hooks: legs to the corners of the caught cell, hook_hold.h).
//
// Integration, per physics step h, in n sub-steps of h / n, all forces explicit (symplectic Euler):
//   - the elastic backbone of every taut tie, cord and hook;
//   - the material's loss as a generalized Maxwell (Prony) element in each (MaxwellArms below):
//     arm forces are internal states, integrated exactly over the sub-step for a constant strain
//     rate, so the loss is the element's own and does not pass through the node masses (the
//     Kelvin–Voigt dashpot applied as an implicit impulse per element faded with refinement);
//   - the rate-independent loss of knotted twine (knot and fibre friction) as a slider in each
//     element (Knot below).
// n comes from the stability bound of the elements' instantaneous stiffness (backbone + arms +
// a sticking knot) and the node masses (omega_max h_sub <= 1, half the symplectic limit), so the
// step never decides the stiffness.
// Rigid ends (multirotor attachment points, hooks on the aircraft) move on the straight line given by
// their position and velocity at the start of the step; the forces the net puts on them are
// returned as step means, for the rigid-body step that follows (same step, no lag).
// Pure math (Eigen, double); deterministic; no Bullet.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace netrec::sim::detail {

// The friction of the knots and fibres of a twine strip, as a Jenkins slider in parallel with the
// element's elastic backbone k: a spring slip_k_npm in series with a slider whose limit is
// friction_ratio x the backbone tension k e (friction grows with the load, as on a capstan).
// While the element lengthens the slider slips and the element pulls (1 + zeta) k e; on a
// reversal it sticks (tangent k + slip_k) until it slips the other way at (1 - zeta) k e. The
// loop is self-similar in the amplitude, so one load-unload cycle loses the same fraction of its
// work at any amplitude, rate and resolution (net_material.h, hysteresis_for_loss). Slack: 0.
struct Knot {
  double friction_ratio = 0.0;  // zeta, 0 = none
  double slip_k_npm = 0.0;
  double slider_m = 0.0;        // state: the slider's extension (the series spring's rest)
  // The slider's force at extension e (updating its state), N; 0 when slack.
  double force_n(double k_npm, double extension_m);
  double tangent_k_npm() const { return friction_ratio > 0 ? slip_k_npm : 0.0; }
};

// The viscoelasticity of a material as a Prony series (generalized Maxwell model): arms in
// parallel with the element's elastic backbone k, arm i a spring g_i k in series with a dashpot of
// relaxation time tau_i. Given per unit backbone stiffness, so one law serves every element of a
// material. k is the relaxed (quasi-static, secant) stiffness; the element stiffens with frequency
// to k (1 + sum g_i) (net_material.h, relative_modulus). count = 0: purely elastic.
struct MaxwellArms {
  static constexpr int kMaxArms = 8;
  int count = 0;
  std::array<double, kMaxArms> stiffness_ratio{};  // g_i = k_i / k
  std::array<double, kMaxArms> relaxation_s{};     // tau_i
  double instantaneous_ratio() const;              // 1 + sum g_i: the stiffness of a sudden stretch / k
};

// A law over one sub-step h: for a constant strain rate de / h the arm force q_i (per unit k, m)
// goes exactly to q_i e^{-h/tau_i} + g_i tau_i (1 - e^{-h/tau_i}) de / h.
struct ArmStep {
  ArmStep() = default;
  ArmStep(const MaxwellArms& law, double h_sub_s);
  int count = 0;
  std::array<double, MaxwellArms::kMaxArms> decay{};  // e^{-h/tau_i}
  std::array<double, MaxwellArms::kMaxArms> gain{};   // g_i tau_i (1 - e^{-h/tau_i}) / h, <= g_i
};

// An element's arm forces (per unit k, so in metres of backbone extension) and the extension
// they were last moved to. The arms follow the twine's own extension max(e, 0): a slack element
// sits at its rest length and its arms relax toward zero; they start relaxed at the element's
// first extension (an element held there long before the run).
struct ArmState {
  std::array<double, MaxwellArms::kMaxArms> force_m{};
  double extension_m = 0.0;
  bool started = false;
  // Moves the arms to extension e_m over one sub-step; returns the sum of the arm forces per unit k.
  double advance(const ArmStep& s, double e_m);
};

// A pull-only viscoelastic element between two nodes, while L > L0:
// T = max(0, k (L - L0) + k sum q_i + the knot friction) (a twine cannot push).
// (The ties' knots and arm states are held beside them, MassSpringNet::tie_knots / tie_arms, so
// a net without hysteresis or loss keeps its compact ties.)
struct Tie {
  std::uint32_t a = 0, b = 0;
  double rest_m = 0.0;
  double k_npm = 0.0;
};

// A pull-only cord from a node to a rigid point moving at constant velocity during the step.
struct Cord {
  std::uint32_t node = 0;
  double rest_m = 0.0;
  double k_npm = 0.0;
  Knot knot{};
  MaxwellArms arms{};
  ArmState arm_state{};
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();      // at the start of the step
  Eigen::Vector3d point_mps = Eigen::Vector3d::Zero();    // its velocity during the step
  // Outputs of the last advance(): mean force on the rigid point (toward the node), mean tension.
  Eigen::Vector3d mean_force_n = Eigen::Vector3d::Zero();
  double mean_tension_n = 0.0;
};

// A leg of a hook: a pull-only element of the net's own twine from a rigid point on the aircraft
// (the hook) to a node of the net; the world's hooks hold the net by four, to the corners of the
// caught cell (hook_hold.h). Its viscoelasticity is the twine's (MassSpringNet::tie_arms), each leg
// with its own arm state; its knot (hysteresis) its own.
struct HookLeg {
  std::uint32_t node = 0;
  double rest_m = 0.0;
  double k_npm = 0.0;
  Knot knot{};
};

class MassSpringNet {
 public:
  MassSpringNet() = default;
  // tie_knots: empty (no knot friction) or one per tie; tie_arms: the twine's viscoelastic law,
  // shared by every tie (each tie keeps its own arm state).
  MassSpringNet(std::vector<Eigen::Vector3d> x_m, std::vector<double> mass_kg, std::vector<Tie> ties,
                std::vector<Knot> tie_knots = {}, const MaxwellArms& tie_arms = {});

  void add_cord(const Cord& c) {
    cords_.push_back(c);
    omega_cache_ = -1.0;
    arm_step_h_s_ = -1.0;
  }
  Cord& cord(std::size_t i) { return cords_[i]; }  // to move its rigid end each step
  const std::vector<Cord>& cords() const { return cords_; }
  // A hook at point_m, moving at point_mps during the next step, holding the net by `legs`; its
  // index. The legs' arms start relaxed at their extension in the next advance().
  std::size_t add_hook(const Eigen::Vector3d& point_m, const Eigen::Vector3d& point_mps, std::span<const HookLeg> legs);
  // Its rigid point's position at the start of the next step and its velocity during it.
  void move_hook(std::size_t hook, const Eigen::Vector3d& point_m, const Eigen::Vector3d& point_mps);
  void release_hook(std::size_t hook);  // torn out: its legs pull no more
  std::size_t hook_count() const { return hook_point_m_.size(); }
  const Eigen::Vector3d& hook_point_m(std::size_t hook) const { return hook_point_m_[hook]; }
  // Outputs of the last advance(): the mean force the hook's legs put on its rigid point (toward
  // the net), and leg j's mean tension.
  Eigen::Vector3d hook_mean_force_n(std::size_t hook) const;
  double leg_mean_tension_n(std::size_t hook, std::size_t leg) const;
  // External force per node held over the step (aerodynamics), N.
  std::vector<Eigen::Vector3d>& external_force_n() { return f_ext_; }

  // Advance by h_s under gravity (m/s^2, NED), in substeps_for(h_s) sub-steps.
  void advance(double h_s, const Eigen::Vector3d& gravity_mps2);
  // Sub-steps per step of h_s from the stability bound (recomputed when hooks change).
  int substeps_for(double h_s) const;
  // Bound on the highest natural frequency of the free nodes' elements at their instantaneous
  // stiffness (rad/s, Gershgorin).
  double omega_max_radps() const;

  void set_velocity(const Eigen::Vector3d& v_mps) { v_.assign(v_.size(), v_mps); }
  void set_velocities(const std::vector<Eigen::Vector3d>& v_mps) { v_ = v_mps; }
  // Galilean re-basing (simulation frame): subtract from every node.
  void boost(const Eigen::Vector3d& dv_mps);
  void shift(const Eigen::Vector3d& dx_m);

  std::size_t size() const { return x_.size(); }
  const std::vector<Eigen::Vector3d>& x() const { return x_; }
  const std::vector<Eigen::Vector3d>& v() const { return v_; }
  const std::vector<double>& mass_kg() const { return m_; }
  const std::vector<Tie>& ties() const { return ties_; }
  const std::vector<Knot>& tie_knots() const { return tie_knots_; }
  const MaxwellArms& tie_arms() const { return tie_arms_; }

 private:
  // Adds the elements' forces at the current positions to f_, which holds the external forces
  // on entry (also advances the knots' and arms' state).
  void element_forces(double t_in_step_s, double weight);
  void tie_forces();
  template <bool kArms>
  void tie_forces_fused();
  void tie_forces_with_knots();
  // The hooks' legs, after the cords (so every node sums its forces in the order it always did).
  void leg_forces(double t_in_step_s, double weight);
  void leg_forces_fused(double weight);
  void leg_forces_with_knots(double weight);
  void start_new_legs();
  void append_leg_pair(bool knots);
  void prepare_arm_steps(double h_sub_s);

  std::vector<Eigen::Vector3d> x_, v_, f_, f_ext_;
  std::vector<double> m_, w_;                  // mass and inverse mass
  std::vector<Tie> ties_;
  std::vector<Knot> tie_knots_;                // empty or one per tie
  MaxwellArms tie_arms_;
  // The ties as structure of arrays, padded to an even count so that tie_forces() takes them two
  // at a time in one fused SSE2 pass (80 % of a fine net's time is there): their nodes, rest
  // lengths and backbone stiffnesses (a padding tie joins node 0 to itself with rest 1 m, so it is
  // always slack and never scatters), their arms (in pair blocks: arm_index in the .cpp), the
  // extension each tie's arms last moved to, and whether they have started (all ties start at the
  // first tie_forces(): each call moves every tie's arms).
  std::size_t tie_stride_ = 0;                 // ties_.size() rounded up to even
  std::vector<std::uint32_t> tie_a_, tie_b_;
  std::vector<double> tie_rest_m_, tie_k_npm_;
  std::vector<double> tie_arm_force_m_, tie_arm_ext_m_;
  bool tie_arms_started_ = false;
  ArmStep tie_step_;                           // the laws at the sub-step prepared last
  std::vector<ArmStep> cord_steps_;
  double arm_step_h_s_ = -1.0;
  std::vector<Cord> cords_;
  // The hooks: rigid points, each with its legs consecutive in the legs' arrays from its first to
  // the next hook's (legs_end); a released hook's legs have k = 0 and no knot.
  std::vector<Eigen::Vector3d> hook_point_m_, hook_point_mps_, hook_point_now_m_;
  std::vector<std::uint32_t> hook_first_leg_;
  std::size_t legs_end(std::size_t hook) const;
  // The legs as structure of arrays like the ties (two at a time in one fused pass; padded to an
  // even count by a leg of k = 0 that never pulls): node, hook, rest, backbone, arms (pair blocks),
  // the extension its arms last moved to, knots (empty unless a leg has friction), and the step
  // means. Legs from legs_started_ on have not been advanced yet.
  std::size_t leg_count_ = 0;                  // real legs; the arrays hold leg_count_ rounded up to even
  std::vector<std::uint32_t> leg_node_, leg_hook_;
  std::vector<double> leg_rest_m_, leg_k_npm_, leg_arm_force_m_, leg_arm_ext_m_;
  // Per leg, |d|^2 below which it is slack beyond rounding; per pair, whether neither leg has yet
  // been taut (all arms and extensions exactly +0): the pass skips such a pair while both stay
  // slack, its update being the identity (60 % of the pairs in a hung catch).
  std::vector<double> leg_slack_len2_m2_;
  std::vector<char> leg_pair_untouched_;
  std::vector<Knot> leg_knots_;
  std::vector<Eigen::Vector3d> leg_mean_force_n_;
  std::vector<double> leg_mean_tension_n_;
  std::size_t legs_started_ = 0;
  mutable double omega_cache_ = -1.0;
};

}  // namespace netrec::sim::detail
