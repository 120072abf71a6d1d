// Hooks and the catch state machine: hook engagement against the net's triangles (a hook tie to
// the point it caught), hook tear-out, and approach -> caught / missed / torn_free / crashed.
#include "netrec/sim/world_impl.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

namespace netrec::sim {

using detail::to_arr;
using detail::to_bt;
using detail::to_eigen;
using Eigen::Vector3d;
using namespace detail;

void World::Impl::update_hooks() {
  if (!aircraft || truth.state == CatchState::kMissed || truth.state == CatchState::kTornFree) return;
  const btTransform& tr = aircraft->getCenterOfMassTransform();
  const double reach = cfg.hooks.engage_distance_m;
  const double t_now = static_cast<double>(steps) * h;
  if (!soft) {
    if (plate_hook) return;
    const btTransform inv = net_plate->getCenterOfMassTransform().inverse();
    for (auto& hk : hooks) {
      const btVector3 l = inv * (tr * to_bt(hk.local));
      if (std::abs(l.x()) <= reach + 0.01 && std::abs(l.y()) <= 0.5 * cfg.net.width_m &&
          std::abs(l.z()) <= 0.5 * cfg.net.height_m) {
        record_impact_start();
        // Perfectly inelastic: weld the aircraft to the plate at the current relative pose.
        const btTransform in_b = net_plate->getCenterOfMassTransform().inverse() * tr;
        plate_hook = std::make_unique<btFixedConstraint>(*aircraft, *net_plate, btTransform::getIdentity(), in_b);
        world->addConstraint(plate_hook.get(), true);
        for (auto& h2 : hooks) h2.engaged = true;
        if (truth.first_hook_t_s < 0) truth.first_hook_t_s = t_now;
        return;
      }
    }
    return;
  }
  const bool window_open = truth.first_hook_t_s < 0 || t_now - truth.first_hook_t_s <= cfg.hooks.engage_window_s;
  if (window_open) {
    Eigen::AlignedBox3d box;
    for (const auto& x : cloth.x()) box.extend(x);
    const double pad = reach + 0.05;
    box.min().array() -= pad;
    box.max().array() += pad;
    for (auto& hk : hooks) {
      if (hk.engaged) continue;
      const Vector3d p = to_eigen(tr * to_bt(hk.local));
      if (!box.contains(p)) continue;
      // The hook holds the net where it caught it by legs to the caught cell's corners, each as
      // long as the twine between (hook_hold.h), at no less than its current length (no pull at
      // engagement; snapping the net onto the hook gave 450 N spikes in the experiments,
      // shared/notes/bullet-net.md). The caught twine's material: stiffness, loss, hysteresis.
      const std::optional<detail::CaughtPoint> caught = detail::caught_point(geom, cloth.x(), p, reach);
      if (!caught) continue;
      if (truth.first_hook_t_s < 0) {
        record_impact_start();
        truth.first_hook_t_s = t_now;
      }
      const auto legs = detail::hook_legs(detail::grid_of(cfg.net), *caught, cloth.x(), p, detail::leg_material_of(cfg.net.material));
      hk.engaged = true;
      hk.cloth_hook = static_cast<int>(cloth.add_hook(p, point_velocity(*aircraft, p), legs));
    }
  }
  // Hook strength: the mean force the net put on the hook over the last step.
  if (cfg.hooks.break_force_n > 0) {
    for (auto& hk : hooks) {
      if (hk.cloth_hook < 0) continue;
      // The hook's pull: its legs' mean forces together.
      if (cloth.hook_mean_force_n(static_cast<std::size_t>(hk.cloth_hook)).norm() > cfg.hooks.break_force_n) {
        cloth.release_hook(static_cast<std::size_t>(hk.cloth_hook));
        hk.broken = true;
        hk.cloth_hook = -1;
      }
    }
  }
}

void World::Impl::update_state() {
  int engaged = 0, held = 0;
  for (const auto& hk : hooks) {
    engaged += hk.engaged ? 1 : 0;
    held += (hk.engaged && !hk.broken) ? 1 : 0;
  }
  truth.hooks_engaged = held;
  if (!aircraft) return;
  const Vector3d pa = to_eigen(aircraft->getCenterOfMassPosition());
  // Ground contact before any catch = crashed; after one the aircraft falling is part of torn_free.
  if ((truth.state == CatchState::kApproach || truth.state == CatchState::kMissed) &&
      pa.z() + frame_origin.z() > cfg.world.ground_down_m)
    truth.state = CatchState::kCrashed;
  if (truth.state == CatchState::kApproach) {
    if (engaged > 0) {
      truth.state = CatchState::kCaught;
    } else {
      const double c = std::cos(cfg.aircraft.course_deg * kDeg), s = std::sin(cfg.aircraft.course_deg * kDeg);
      const Vector3d along(c, s, 0);
      if ((pa - net_centroid()).dot(along) > 3.0) truth.state = CatchState::kMissed;
    }
  } else if (truth.state == CatchState::kCaught && held == 0) {
    truth.state = CatchState::kTornFree;
  }
}

}  // namespace netrec::sim
