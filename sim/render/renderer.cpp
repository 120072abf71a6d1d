#include "netrec/render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "netrec/render/font.h"
#include "netrec/render/view_math.h"

namespace netrec::render {

using namespace detail;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Sun direction (towards the light) in NED: from the south-west, high.
const Vec3 kSun = normalized(Vec3{-0.3, -0.4, -1.0});

void color(const std::uint8_t c[3], double shade = 1.0) {
  const double s = std::clamp(shade, 0.0, 1.0) / 255.0;
  glColor3d(c[0] * s, c[1] * s, c[2] * s);
}
void vertex(Vec3 p) { glVertex3d(p.x, p.y, p.z); }

// Lambert-ish flat shading, two-sided (nets and thin wings are seen from both sides).
double shade_of(Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = normalized(cross(b - a, c - a));
  return 0.70 + 0.30 * std::abs(dot(n, kSun));
}

void triangle(Vec3 a, Vec3 b, Vec3 c, const std::uint8_t rgb[3]) {
  color(rgb, shade_of(a, b, c));
  vertex(a);
  vertex(b);
  vertex(c);
}

// Axis-aligned box in a body frame (centre, half extents), drawn as 12 shaded triangles.
void body_box(Vec3 pos, Quat q, Vec3 centre_b, Vec3 half_b, const std::uint8_t rgb[3]) {
  Vec3 v[8];
  for (int i = 0; i < 8; ++i) {
    const Vec3 local{centre_b.x + ((i & 1) ? half_b.x : -half_b.x), centre_b.y + ((i & 2) ? half_b.y : -half_b.y),
                     centre_b.z + ((i & 4) ? half_b.z : -half_b.z)};
    v[i] = pos + rotate(q, local);
  }
  static constexpr int kFaces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  glBegin(GL_TRIANGLES);
  for (const auto& f : kFaces) {
    triangle(v[f[0]], v[f[1]], v[f[2]], rgb);
    triangle(v[f[0]], v[f[2]], v[f[3]], rgb);
  }
  glEnd();
}

void draw_multirotor(const MultirotorView& m) {
  if (!m.visible || !finite(m.position_ned_m)) return;
  const Vec3 p = m.position_ned_m;
  const Quat q = m.attitude;
  const double r = m.motor_to_motor_m / 2.0;
  body_box(p, q, {0, 0, 0}, {0.15, 0.15, 0.06}, Palette::kMultirotor);
  const int n = std::max(3, m.rotor_count);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * (i + 0.5) / n;
    const Vec3 dir{std::cos(a), std::sin(a), 0.0};
    // Arm: thin box from the body to the motor, rotated by building it from two points.
    const Vec3 motor_b = dir * r;
    const Vec3 side_b{-dir.y * 0.02, dir.x * 0.02, 0.0};
    const Vec3 a0 = p + rotate(q, side_b), a1 = p + rotate(q, side_b * -1.0);
    const Vec3 b0 = p + rotate(q, motor_b + side_b), b1 = p + rotate(q, motor_b - side_b);
    const Vec3 up_b = rotate(q, Vec3{0, 0, -0.03});
    glBegin(GL_TRIANGLES);
    triangle(a0, b0, b1, Palette::kMultirotor);
    triangle(a0, b1, a1, Palette::kMultirotor);
    triangle(a0 + up_b, b0 + up_b, b0, Palette::kMultirotor);
    triangle(a0 + up_b, b0, a0, Palette::kMultirotor);
    glEnd();
    // Motor can and rotor disc (a thin cylinder so it is visible edge-on from the side).
    body_box(p, q, motor_b + Vec3{0, 0, -0.05}, {0.03, 0.03, 0.04}, Palette::kMultirotor);
    const Vec3 hub = p + rotate(q, motor_b + Vec3{0, 0, -0.10});
    const Vec3 thick = rotate(q, Vec3{0, 0, -0.015});
    constexpr int kSeg = 14;
    glBegin(GL_TRIANGLES);
    for (int k = 0; k < kSeg; ++k) {
      const double t0 = 2.0 * kPi * k / kSeg, t1 = 2.0 * kPi * (k + 1) / kSeg;
      const Vec3 e0 = hub + rotate(q, Vec3{std::cos(t0), std::sin(t0), 0.0} * m.rotor_radius_m);
      const Vec3 e1 = hub + rotate(q, Vec3{std::cos(t1), std::sin(t1), 0.0} * m.rotor_radius_m);
      color(Palette::kRotor, 0.95);
      vertex(hub);
      vertex(e0);
      vertex(e1);
      color(Palette::kRotor, 0.80);
      vertex(e0);
      vertex(e1);
      vertex(e1 + thick);
      vertex(e0);
      vertex(e1 + thick);
      vertex(e0 + thick);
    }
    glEnd();
  }
  // Landing gear: two skids under the body (reads as "multirotor" from the side).
  for (double s : {-1.0, 1.0}) {
    const Vec3 top0 = p + rotate(q, Vec3{0.12, s * 0.15, 0.05});
    const Vec3 top1 = p + rotate(q, Vec3{-0.12, s * 0.15, 0.05});
    const Vec3 bot0 = p + rotate(q, Vec3{0.18, s * 0.22, 0.35});
    const Vec3 bot1 = p + rotate(q, Vec3{-0.18, s * 0.22, 0.35});
    glLineWidth(2.0f);
    color(Palette::kMultirotor);
    glBegin(GL_LINES);
    vertex(top0);
    vertex(bot0);
    vertex(top1);
    vertex(bot1);
    vertex(bot0 + rotate(q, Vec3{0.1, 0, 0}));
    vertex(bot1 - rotate(q, Vec3{0.1, 0, 0}));
    glEnd();
  }
}

// Skywalker X8 class flying wing: swept planform with a thick centre body and winglets.
void draw_aircraft(const FixedWingView& a) {
  if (!a.visible || !finite(a.position_ned_m)) return;
  const Vec3 p = a.position_ned_m;
  const Quat q = a.attitude;
  const double half = a.span_m / 2.0;
  const double cr = a.root_chord_m;
  const double ct = a.tip_chord_m;
  const double nose_x = a.nose_x_m;
  const double tip_le = nose_x - std::tan(a.sweep_deg * kPi / 180.0) * half;
  auto w = [&](double x, double y, double z) { return p + rotate(q, Vec3{x, y, z}); };
  // Outline at z = 0, going round: nose, right tip LE, right tip TE, tail notch, left ...
  const Vec3 outline[] = {w(nose_x, 0, 0),      w(tip_le, half, 0), w(tip_le - ct, half, 0),
                          w(nose_x - cr, 0, 0), w(tip_le - ct, -half, 0), w(tip_le, -half, 0)};
  const Vec3 top = w(nose_x - 0.35 * cr, 0, -0.09 * cr);
  const Vec3 bot = w(nose_x - 0.35 * cr, 0, 0.09 * cr);
  glBegin(GL_TRIANGLES);
  for (int i = 0; i < 6; ++i) {
    const Vec3 e0 = outline[i], e1 = outline[(i + 1) % 6];
    triangle(top, e0, e1, Palette::kAircraft);
    triangle(bot, e1, e0, Palette::kAircraft);
  }
  // Winglets (up = -z body) at both tips.
  for (double s : {-1.0, 1.0}) {
    triangle(w(tip_le, s * half, 0), w(tip_le - ct, s * half, 0), w(tip_le - ct, s * half, -0.18 * a.span_m / 2.12),
             Palette::kAircraft);
  }
  glEnd();
  // Fuselage pod and the propeller disc at the tail (pusher).
  body_box(p, q, {nose_x - 0.30 * cr, 0, 0}, {0.30 * cr, 0.07, 0.08}, Palette::kAircraft);
}

void draw_net(const NetMeshView& net) {
  const auto& v = net.vertices_ned_m;
  const std::size_t nv = v.size();
  auto ok = [&](std::uint32_t i) { return i < nv && finite(v[i]); };
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  glBegin(GL_TRIANGLES);
  for (std::size_t i = 0; i + 2 < net.indices.size(); i += 3) {
    const std::uint32_t a = net.indices[i], b = net.indices[i + 1], c = net.indices[i + 2];
    if (!ok(a) || !ok(b) || !ok(c)) continue;
    triangle(v[a], v[b], v[c], Palette::kNet);
  }
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  // Mesh edges, darker: makes the net read as a net and shows its deformation.
  glLineWidth(1.0f);
  color(Palette::kNet, 0.55);
  glBegin(GL_LINES);
  for (std::size_t i = 0; i + 2 < net.indices.size(); i += 3) {
    const std::uint32_t t[3] = {net.indices[i], net.indices[i + 1], net.indices[i + 2]};
    if (!ok(t[0]) || !ok(t[1]) || !ok(t[2])) continue;
    for (int k = 0; k < 3; ++k) {
      vertex(v[t[k]]);
      vertex(v[t[(k + 1) % 3]]);
    }
  }
  glEnd();
}

void draw_wires(const Scene& s) {
  glLineWidth(2.0f);
  color(Palette::kWire);
  for (const auto& w : s.wires) {
    if (w.points_ned_m.size() < 2) continue;
    glBegin(GL_LINE_STRIP);
    for (const Vec3& p : w.points_ned_m) {
      if (finite(p)) vertex(p);
    }
    glEnd();
  }
}

void draw_surface(const Scene& s, const Camera& cam) {
  const double z = s.surface_down_m;
  const std::uint8_t* base = s.surface == Surface::kSea ? Palette::kSea : Palette::kGround;
  const Vec3 c = cam.target_ned_m;
  const double r = cam.far_m * 0.9;
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 2.0f);
  // Slightly darker far away (haze towards the horizon is added by the sky gradient).
  glBegin(GL_TRIANGLES);
  color(base);
  vertex({c.x - r, c.y - r, z});
  vertex({c.x + r, c.y - r, z});
  vertex({c.x + r, c.y + r, z});
  vertex({c.x - r, c.y - r, z});
  vertex({c.x + r, c.y + r, z});
  vertex({c.x - r, c.y + r, z});
  glEnd();
  // Runway strip on the surface under the path, with the catch point.
  if (s.runway.enabled) {
    const Vec3 f{std::cos(s.runway.course_rad), std::sin(s.runway.course_rad), 0.0};
    const Vec3 rt{-f.y, f.x, 0.0};
    Vec3 o = s.runway.origin_ned_m;
    o.z = z;
    const Vec3 hw = rt * (s.runway.width_m / 2.0);
    const Vec3 len = f * s.runway.length_m;
    glPolygonOffset(1.0f, 1.0f);
    glBegin(GL_TRIANGLES);
    color(Palette::kRunway);
    vertex(o - hw);
    vertex(o + len - hw);
    vertex(o + len + hw);
    vertex(o - hw);
    vertex(o + len + hw);
    vertex(o + hw);
    glEnd();
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  // 10 m grid around the camera target: the readable scale on the surface.
  const std::uint8_t grid[3] = {static_cast<std::uint8_t>(std::min(255, base[0] + 35)),
                                static_cast<std::uint8_t>(std::min(255, base[1] + 35)),
                                static_cast<std::uint8_t>(std::min(255, base[2] + 35))};
  const double step = 10.0, extent = 200.0;
  const double gx = std::round(c.x / step) * step, gy = std::round(c.y / step) * step;
  glLineWidth(1.0f);
  color(grid);
  glBegin(GL_LINES);
  for (double d = -extent; d <= extent; d += step) {
    vertex({gx + d, gy - extent, z});
    vertex({gx + d, gy + extent, z});
    vertex({gx - extent, gy + d, z});
    vertex({gx + extent, gy + d, z});
  }
  glEnd();
  if (s.runway.enabled) {
    const Vec3 f{std::cos(s.runway.course_rad), std::sin(s.runway.course_rad), 0.0};
    Vec3 o = s.runway.origin_ned_m;
    const std::uint8_t white[3] = {235, 235, 235};
    const std::uint8_t red[3] = {220, 40, 40};
    // Dashed centre line on the surface and the along-track axis at path height.
    glLineWidth(2.0f);
    color(white);
    glBegin(GL_LINES);
    for (double x = 0.0; x < s.runway.length_m; x += 6.0) {
      vertex(Vec3{o.x, o.y, z} + f * x);
      vertex(Vec3{o.x, o.y, z} + f * (x + 3.0));
    }
    glEnd();
    glLineWidth(1.0f);
    glBegin(GL_LINES);
    for (double x = 0.0; x < s.runway.length_m; x += 4.0) {
      vertex(o + f * x);
      vertex(o + f * (x + 1.0));
    }
    glEnd();
    if (s.runway.catch_point_m >= 0.0) {
      const Vec3 cp = o + f * s.runway.catch_point_m;
      glLineWidth(2.0f);
      color(red);
      glBegin(GL_LINES);
      vertex({cp.x, cp.y, z});
      vertex(cp);
      glEnd();
    }
  }
}

void draw_deck(const ShipDeckView& d) {
  if (!d.enabled) return;
  Quat q{std::cos(d.heading_rad / 2.0), 0.0, 0.0, std::sin(d.heading_rad / 2.0)};
  // Deck top at center.z; the hull below it down to 3 m under the deck.
  body_box(d.center_ned_m, q, {0, 0, 1.5}, {d.length_m / 2.0, d.width_m / 2.0, 1.5}, Palette::kDeck);
}

void sky_gradient() {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glBegin(GL_TRIANGLES);
  const std::uint8_t top[3] = {95, 145, 215};
  color(top);
  glVertex2d(-1, 1);
  glVertex2d(1, 1);
  color(Palette::kSky);
  glVertex2d(1, -1);
  color(top);
  glVertex2d(-1, 1);
  color(Palette::kSky);
  glVertex2d(1, -1);
  glVertex2d(-1, -1);
  glEnd();
  glEnable(GL_DEPTH_TEST);
}

// Label and scale bar are drawn on the CPU into the read-back image (exact, font-independent).
void overlay(Image& img, const Scene& s, const Camera& cam, const RenderOptions& o) {
  const std::uint8_t* white = Palette::kLabel;
  if (o.draw_label) {
    char line1[160];
    std::snprintf(line1, sizeof line1, "T = %.3f S   %s   %s", s.t_s, s.state.empty() ? "-" : s.state.c_str(),
                  s.event.c_str());
    std::string line2 = cam.name;
    if (!s.note.empty()) line2 += "   " + s.note;
    const int scale = img.height >= 600 ? 3 : 2;
    const int lh = (kGlyphHeight + 3) * scale;
    const int w = std::max(text_width_px(line1, scale), text_width_px(line2, scale)) + 4 * scale;
    shade_rect(img, 0, 0, w, 2 * lh + 2 * scale, 0.45);
    draw_text(img, 2 * scale, 2 * scale, line1, scale, white);
    draw_text(img, 2 * scale, 2 * scale + lh, line2, scale, white);
  }
  if (o.draw_scale_bar) {
    // Metres per pixel at the camera target's depth (what the bar measures).
    const double d = norm(cam.target_ned_m - cam.eye_ned_m);
    const double px_per_m = img.height / (2.0 * std::tan(cam.fov_y_rad / 2.0) * d);
    double bar_m = 1.0;
    for (double cand : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
      if (cand * px_per_m <= img.width * 0.25) bar_m = cand;
    }
    const int len = static_cast<int>(std::lround(bar_m * px_per_m));
    const int scale = img.height >= 600 ? 2 : 1;
    const int x0 = 12 * scale, y0 = img.height - 14 * scale;
    char text[48];
    std::snprintf(text, sizeof text, "%g M AT TARGET", bar_m);
    shade_rect(img, x0 - 4 * scale, y0 - 12 * scale, std::max(len, text_width_px(text, scale)) + 8 * scale, 22 * scale, 0.5);
    fill_rect(img, x0, y0, len, 2 * scale, white);
    fill_rect(img, x0, y0 - 3 * scale, scale, 8 * scale, white);
    fill_rect(img, x0 + len - scale, y0 - 3 * scale, scale, 8 * scale, white);
    draw_text(img, x0, y0 - 11 * scale, text, scale, white);
  }
}

// Two allocations inside Mesa (22.3, gallium frontends/osmesa/osmesa.c) are never freed, whatever
// we call, and LeakSanitizer reports them at exit:
// - OSMesaMakeCurrent creates the context's framebuffer (osmesa_buffer + st_framebuffer_iface,
//   registered with the state tracker) on first use; OSMesaDestroyContext never frees it (Mesa
//   destroys it only when a later MakeCurrent changes size or format). ~200 B per context.
// - the first OSMesaCreateContextExt of the process allocates the state tracker's private data
//   (16 B); Mesa's atexit handler frees the manager but not that.
// libOSMesa has no frame pointers, so the reports' stacks stop inside Mesa with no symbol and a
// suppression file cannot name the function. In sanitizer builds we exclude exactly the
// allocations made during these two calls from leak checking; everything else stays checked.
// (A context we forgot to destroy would stay reachable from Mesa's globals, so LeakSanitizer
// could never report that one: ~Renderer is the one place that destroys it.)
#if defined(__SANITIZE_ADDRESS__)
#define NETREC_MESA_LEAKS_UNCHECKED(why) __lsan::ScopedDisabler why
#else
#define NETREC_MESA_LEAKS_UNCHECKED(why)
#endif

OSMesaContext create_context() {
  NETREC_MESA_LEAKS_UNCHECKED(mesa_keeps_its_private_data_until_exit);
  return OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
}

bool make_current(OSMesaContext ctx, std::uint8_t* rgba, int w, int h) {
  NETREC_MESA_LEAKS_UNCHECKED(mesa_keeps_this_buffer_until_exit);
  return OSMesaMakeCurrent(ctx, rgba, GL_UNSIGNED_BYTE, w, h) == GL_TRUE;
}
}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> rgba;
};

Renderer::Renderer(const RenderOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  if (options_.width <= 0 || options_.height <= 0 || options_.width > 8192 || options_.height > 8192) {
    throw std::runtime_error("Renderer: invalid size " + std::to_string(options_.width) + "x" +
                             std::to_string(options_.height));
  }
  impl_->ctx = create_context();
  if (!impl_->ctx) throw std::runtime_error("Renderer: OSMesaCreateContextExt failed (no OSMesa driver?)");
  impl_->rgba.resize(static_cast<std::size_t>(options_.width) * options_.height * 4);
}

Renderer::~Renderer() {
  if (!impl_ || !impl_->ctx) return;
  // Unbind first: a destroyed context must not stay current on this thread.
  if (OSMesaGetCurrentContext() == impl_->ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(impl_->ctx);
}

Image Renderer::render(const Scene& scene, const Camera& camera) {
  const int w = options_.width, h = options_.height;
  if (!make_current(impl_->ctx, impl_->rgba.data(), w, h)) {
    throw std::runtime_error("Renderer: OSMesaMakeCurrent failed");
  }
  glViewport(0, 0, w, h);
  glClearColor(Palette::kSky[0] / 255.f, Palette::kSky[1] / 255.f, Palette::kSky[2] / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  sky_gradient();
  glDepthFunc(GL_LEQUAL);
  const Mat4 proj = projection_matrix(camera, w, h);
  const Mat4 view = view_matrix(camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(proj.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());
  glShadeModel(GL_FLAT);
  draw_surface(scene, camera);
  draw_deck(scene.deck);
  for (const auto& m : scene.multirotors) draw_multirotor(m);
  draw_net(scene.net);
  draw_wires(scene);
  draw_aircraft(scene.aircraft);
  glFinish();

  // OSMesa's buffer has row 0 at the bottom; the image has row 0 at the top.
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = &impl_->rgba[static_cast<std::size_t>(h - 1 - y) * w * 4];
    std::uint8_t* dst = img.at(0, y);
    for (int x = 0; x < w; ++x, src += 4, dst += 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }
  overlay(img, scene, camera, options_);
  return img;
}

}  // namespace netrec::render
