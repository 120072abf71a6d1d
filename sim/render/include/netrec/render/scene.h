// Plain description of one instant of a catch, for the offscreen renderer (netrec_render).
//
// No Bullet, Eigen or LCM types: the simulator (sim/), the HIL runner (hil/) and replay tools
// fill this struct from whatever they hold, and the renderer never reaches back into them.
// All positions are in the local NED frame of the run, in metres (x north, y east, z down);
// attitudes are body->NED unit quaternions (w, x, y, z), body axes x forward, y right, z down
// (the convention of vehicle_state_t). Everything is owned by value; a Scene is cheap to copy
// apart from the net mesh and wires.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace netrec::render {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// Body->NED rotation; identity = body axes aligned with N/E/D (nose north, level).
struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// One multirotor (DJI S1000+ class octocopter by default: 1 m motor-to-motor).
struct MultirotorView {
  Vec3 position_ned_m;  // centre of gravity
  Quat attitude;        // body->NED
  int rotor_count = 8;
  double motor_to_motor_m = 1.0;  // diameter of the motor circle
  double rotor_radius_m = 0.19;   // drawn as a disc
  bool visible = true;
};

// Fixed-wing (Skywalker X8 class flying wing). Position is the centre of gravity.
struct FixedWingView {
  Vec3 position_ned_m;
  Quat attitude;  // body->NED, x forward (nose)
  double span_m = 2.12;
  double root_chord_m = 0.70;  // nose to trailing edge at the centre line
  double sweep_deg = 30.0;     // leading-edge sweep
  // The simulator's planform (sim::planform_of, sim/world/include/netrec/sim/airframe_outline.h),
  // so the picture is the hull the net catches: nose ahead of the CoM, and the tip chord.
  double nose_x_m = 0.35;
  double tip_chord_m = 0.315;
  bool visible = true;
};

// A wire from a multirotor attachment point down to the net corner, as a polyline (>= 2 points;
// a straight wire is 2 points). Drawn as a thin line.
struct WireView {
  std::vector<Vec3> points_ned_m;
};

// The deformed net as simulated: triangle mesh. indices holds 3 entries per triangle into
// vertices_ned_m. Empty = no net drawn.
struct NetMeshView {
  std::vector<Vec3> vertices_ned_m;
  std::vector<std::uint32_t> indices;
};

// The virtual runway of the recovery: along-track axis starting at origin_ned_m on course_rad
// (clockwise from north), drawn as a painted strip on the surface under the path plus the
// centre line at path height.
struct RunwayView {
  bool enabled = true;
  Vec3 origin_ned_m;        // path-frame origin (z is the path altitude, negative = above ground)
  double course_rad = 0.0;  // direction of the along-track axis, clockwise from north
  double length_m = 120.0;
  double width_m = 6.0;
  double catch_point_m = -1.0;  // along-track position of the catch point r_c; < 0 = not drawn
};

// Optional ship deck (a grey rectangle at deck height), e.g. for a recovery from a vessel.
struct ShipDeckView {
  bool enabled = false;
  Vec3 center_ned_m;  // z = deck height (negative = above sea level)
  double heading_rad = 0.0;
  double length_m = 30.0;
  double width_m = 10.0;
};

enum class Surface { kSea, kGround };

struct Scene {
  // Label drawn in the image corner: "t = 12.34 s  CATCH  <event>  <note>".
  double t_s = 0.0;
  std::string state;  // supervisor state name, e.g. "APPROACH"
  std::string event;  // snapshot event, e.g. "impact"
  std::string note;   // free text (scenario name, reason of an ABORT, ...)

  Surface surface = Surface::kSea;
  double surface_down_m = 0.0;  // NED z of the sea/ground plane (0 = the NED origin's height)

  MultirotorView multirotors[2];
  WireView wires[2];  // wire i hangs from multirotor i
  NetMeshView net;
  FixedWingView aircraft;
  RunwayView runway;
  ShipDeckView deck;
};

}  // namespace netrec::render
