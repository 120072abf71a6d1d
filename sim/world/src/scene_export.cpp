#include "netrec/sim/scene_export.h"

#include "netrec/render/scene.h"
#include "netrec/sim/airframe_outline.h"

namespace netrec::sim {
namespace {
render::Vec3 v3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
render::Quat q4(const std::array<double, 4>& q) { return {q[0], q[1], q[2], q[3]}; }
}  // namespace

void fill_scene(const World& world, render::Scene& scene) {
  const Truth& t = world.truth();
  const SimConfig& cfg = world.config();
  scene.t_s = t.t_s;
  for (int i = 0; i < 2; ++i) {
    auto& m = scene.multirotors[i];
    m.position_ned_m = v3(t.multirotors[i].position_ned_m);
    m.attitude = q4(t.multirotors[i].attitude_q_wxyz);
    m.rotor_count = cfg.multirotor.motor_count;
    m.motor_to_motor_m = cfg.multirotor.motor_to_motor_m;
    scene.wires[i].points_ned_m = {v3(t.wires[i].attach_ned_m), v3(t.wires[i].corner_ned_m)};
  }
  const NetMesh mesh = world.net_mesh();
  scene.net.vertices_ned_m.clear();
  scene.net.vertices_ned_m.reserve(mesh.vertices_ned_m.size());
  for (const auto& p : mesh.vertices_ned_m) scene.net.vertices_ned_m.push_back(v3(p));
  scene.net.indices = mesh.indices;
  scene.aircraft.position_ned_m = v3(t.aircraft.position_ned_m);
  scene.aircraft.attitude = q4(t.aircraft.attitude_q_wxyz);
  scene.aircraft.span_m = cfg.aircraft.span_m;
  scene.aircraft.root_chord_m = cfg.aircraft.root_chord_m;
  scene.aircraft.sweep_deg = cfg.aircraft.sweep_deg;
  const Planform pf = planform_of(cfg.aircraft);
  scene.aircraft.nose_x_m = pf.x_nose_m;
  scene.aircraft.tip_chord_m = pf.x_tip_le_m - pf.x_tip_te_m;
  scene.aircraft.visible = cfg.aircraft.enabled;
  const auto& s1 = cfg.multirotor.start_ned_m_1;
  const auto& s2 = cfg.multirotor.start_ned_m_2;
  scene.runway.enabled = true;
  scene.runway.origin_ned_m = {0.5 * (s1[0] + s2[0]), 0.5 * (s1[1] + s2[1]), cfg.aircraft.start_ned_m[2]};
  scene.runway.course_rad = cfg.aircraft.course_deg * 3.14159265358979323846 / 180.0;
  scene.surface_down_m = cfg.world.ground_down_m;
}

}  // namespace netrec::sim
