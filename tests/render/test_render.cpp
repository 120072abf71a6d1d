// Headless rendering tests: the images are made with OSMesa, written as PNG, read back with
// libpng, and checked for the objects of the scene at the pixels where our own projection of the
// scene puts them (not just that a file exists).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "netrec/render/camera.h"
#include "netrec/render/demo_scene.h"
#include "netrec/render/font.h"
#include "netrec/render/image.h"
#include "netrec/render/renderer.h"
#include "netrec/render/snapshot_recorder.h"

namespace fs = std::filesystem;
using namespace netrec::render;

namespace {

using Pred = std::function<bool(const std::uint8_t*)>;

// Colour classes, wide enough for the flat shading factor 0.55..1.0 applied to the palette.
bool is_net(const std::uint8_t* p) {
  return p[0] > 120 && p[1] > 0.35 * p[0] && p[1] < 0.75 * p[0] && p[2] < 40;
}
bool is_aircraft(const std::uint8_t* p) {
  return p[0] > 100 && p[2] > 100 && p[1] < 50 && std::abs(p[0] - p[2]) < 30;
}
bool is_multirotor(const std::uint8_t* p) { return p[0] < 60 && p[1] < 60 && p[2] < 60; }
bool is_wire(const std::uint8_t* p) { return p[0] > 200 && p[1] > 200 && p[2] < 80; }

struct Box {
  double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
  void add(const PixelPos& px) {
    u0 = std::min(u0, px.u_px);
    v0 = std::min(v0, px.v_px);
    u1 = std::max(u1, px.u_px);
    v1 = std::max(v1, px.v_px);
  }
  double area() const { return std::max(0.0, u1 - u0) * std::max(0.0, v1 - v0); }
};

Box project_points(const Camera& cam, const Image& img, const std::vector<Vec3>& pts, double margin_px) {
  Box b;
  for (const Vec3& p : pts) {
    auto px = project(cam, img.width, img.height, p);
    if (px) b.add(*px);
  }
  b.u0 -= margin_px;
  b.v0 -= margin_px;
  b.u1 += margin_px;
  b.v1 += margin_px;
  return b;
}

int count_in(const Image& img, const Box& b, const Pred& pred) {
  int n = 0;
  const int x0 = std::max(0, static_cast<int>(b.u0)), x1 = std::min(img.width - 1, static_cast<int>(b.u1));
  const int y0 = std::max(0, static_cast<int>(b.v0)), y1 = std::min(img.height - 1, static_cast<int>(b.v1));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}

int count_all(const Image& img, const Pred& pred) {
  return count_in(img, Box{0, 0, static_cast<double>(img.width), static_cast<double>(img.height)}, pred);
}

// Aircraft outline points (nose, tips, tail) for its projected box.
std::vector<Vec3> aircraft_points(const FixedWingView& a) {
  const double h = a.span_m / 2;
  std::vector<Vec3> pts;
  // Level, nose north (identity attitude) in these scenes: body = NED offsets.
  // The view's planform (nose ahead of the CoG, 30 deg sweep, tip chord), winglets 0.18 m high,
  // centre body +-0.09 chord thick.
  const double nose = a.nose_x_m, tip_le = nose - std::tan(a.sweep_deg * M_PI / 180) * h;
  const double tip_te = tip_le - a.tip_chord_m;
  for (Vec3 d : {Vec3{nose, 0, 0}, Vec3{tip_le, h, 0}, Vec3{tip_te, -h, 0}, Vec3{tip_te, h, -0.18},
                 Vec3{tip_le, -h, -0.18}, Vec3{nose - 0.6 * a.root_chord_m, 0, 0.08}}) {
    pts.push_back({a.position_ned_m.x + d.x, a.position_ned_m.y + d.y, a.position_ned_m.z + d.z});
  }
  return pts;
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("netrec_test_render_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Image render_to_png_and_back(Renderer& r, const Scene& s, const Camera& cam, const fs::path& file) {
  const Image img = r.render(s, cam);
  write_png(file.string(), img);
  Image back = read_png(file.string());
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_TRUE(back.rgb == img.rgb) << "PNG round trip changed pixels";
  return back;
}

}  // namespace

TEST(Render, SideViewShowsNetAircraftMultirotorsAndWiresWhereProjected) {
  const fs::path dir = temp_dir("side");
  Renderer r;
  const Scene s = demo_scene();
  const Camera cam = side_camera(s);
  const Image img = render_to_png_and_back(r, s, cam, dir / "side.png");
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 720);

  const Box net = project_points(cam, img, s.net.vertices_ned_m, 2.0);
  ASSERT_GT(net.area(), 2000.0) << "net should be large in the side view";
  // The net is a single connected sheet: most of its projected box is net-coloured.
  EXPECT_GT(count_in(img, net, is_net), 0.5 * net.area());

  const Box ac = project_points(cam, img, aircraft_points(s.aircraft), 3.0);
  EXPECT_GT(count_in(img, ac, is_aircraft), 40);
  // No aircraft colour anywhere else in the image (the box must be where it was drawn).
  EXPECT_EQ(count_in(img, ac, is_aircraft), count_all(img, is_aircraft));

  for (int i = 0; i < 2; ++i) {
    const Vec3 p = s.multirotors[i].position_ned_m;
    const Box m = project_points(cam, img, {{p.x - 0.6, p.y - 0.6, p.z - 0.2}, {p.x + 0.6, p.y + 0.6, p.z + 0.4}}, 2.0);
    EXPECT_GT(count_in(img, m, is_multirotor), 30) << "multirotor " << i;
    const Box w = project_points(cam, img, s.wires[i].points_ned_m, 3.0);
    EXPECT_GT(count_in(img, w, is_wire), 10) << "wire " << i;
  }
  // Above the horizon and away from everything: sky.
  const std::uint8_t* corner = img.at(img.width - 5, 90);
  EXPECT_GT(corner[2], corner[0]);
  EXPECT_FALSE(is_net(corner) || is_aircraft(corner));
  fs::remove_all(dir);
}

TEST(Render, AircraftDrawnAtItsProjectedPosition) {
  Renderer r;
  DemoSceneParams p;
  p.aircraft_behind_m = 8.0;
  const Scene s = demo_scene(p);
  const Camera cam = side_camera(s);
  const Image img = r.render(s, cam);
  Box drawn;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (is_aircraft(img.at(x, y))) {
        drawn.add(PixelPos{static_cast<double>(x), static_cast<double>(y), 0});
        ++n;
      }
  ASSERT_GT(n, 50);
  const auto c = project(cam, img.width, img.height, s.aircraft.position_ned_m);
  ASSERT_TRUE(c.has_value());
  // The projected CoG lies inside the drawn aircraft, and the drawn aircraft fills the projected
  // box of its outline (to within 2 px; 4 px vertically, where the thin winglet tips may not
  // cover a pixel centre): the renderer and project() agree.
  EXPECT_TRUE(c->u_px > drawn.u0 && c->u_px < drawn.u1 && c->v_px > drawn.v0 && c->v_px < drawn.v1);
  const Box ac = project_points(cam, img, aircraft_points(s.aircraft), 0.0);
  EXPECT_NEAR(drawn.u0, ac.u0, 2.0);
  EXPECT_NEAR(drawn.u1, ac.u1, 2.0);
  EXPECT_NEAR(drawn.v0, ac.v0, 4.0);
  EXPECT_NEAR(drawn.v1, ac.v1, 4.0);
}

TEST(Render, AircraftAbsentWhenHiddenAndNetMovesWithItsMesh) {
  Renderer r;
  DemoSceneParams p;
  p.aircraft = false;
  const Scene s = demo_scene(p);
  const Image img = r.render(s, side_camera(s));
  EXPECT_EQ(count_all(img, is_aircraft), 0);
  // Move the net 3 m up: its pixels move to the new projected box and leave the old one.
  Scene moved = s;
  for (Vec3& v : moved.net.vertices_ned_m) v.z -= 3.0;
  const Camera cam = side_camera(s);  // same camera for both
  const Image img2 = r.render(moved, cam);
  const Box old_box = project_points(cam, img2, s.net.vertices_ned_m, 0.0);
  const Box new_box = project_points(cam, img2, moved.net.vertices_ned_m, 0.0);
  EXPECT_GT(count_in(img2, new_box, is_net), 0.5 * new_box.area());
  // The bottom third of the old box no longer overlaps the moved net.
  Box bottom = old_box;
  bottom.v0 = old_box.v1 - (old_box.v1 - old_box.v0) / 3.0;
  EXPECT_LT(count_in(img2, bottom, is_net), 0.05 * bottom.area());
}

TEST(Render, ChaseViewShowsNetAndAircraftFromBehind) {
  Renderer r;
  const Scene s = demo_scene();
  const Camera cam = chase_camera(s);
  // Behind the aircraft along the course (north): eye south of the aircraft.
  EXPECT_LT(cam.eye_ned_m.x, s.aircraft.position_ned_m.x);
  const Image img = r.render(s, cam);
  const Box net = project_points(cam, img, s.net.vertices_ned_m, 1.0);
  EXPECT_GT(count_in(img, net, is_net), 0.4 * net.area());
  const Box ac = project_points(cam, img, aircraft_points(s.aircraft), 3.0);
  EXPECT_GT(count_in(img, ac, is_aircraft), 40);
}

TEST(Render, LabelIsDrawnAndChangesWithTime) {
  RenderOptions o;
  o.width = 640;
  o.height = 360;
  Renderer r(o);
  Scene s = demo_scene();
  const Camera cam = side_camera(s);
  const Image a = r.render(s, cam);
  s.t_s = 13.5;
  const Image b = r.render(s, cam);
  auto white_in_label = [](const Image& img) {
    return count_in(img, Box{0, 0, 300, 40}, [](const std::uint8_t* p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; });
  };
  EXPECT_GT(white_in_label(a), 100);
  // Same scene, different time: only the label differs, and it does.
  int diff = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) diff += a.rgb[i] != b.rgb[i];
  EXPECT_GT(diff, 0);
  RenderOptions no_label = o;
  no_label.draw_label = false;
  no_label.draw_scale_bar = false;
  Renderer r2(no_label);
  EXPECT_EQ(white_in_label(r2.render(s, cam)), 0);
}

TEST(Render, FontDrawsKnownGlyphPixels) {
  Image img(20, 10);
  const std::uint8_t w[3] = {255, 255, 255};
  draw_text(img, 0, 0, "1", 1, w);
  // Glyph '1' row 6 is ".###.", row 0 is "..#..".
  EXPECT_EQ(img.at(2, 0)[0], 255);
  EXPECT_EQ(img.at(0, 0)[0], 0);
  EXPECT_EQ(img.at(1, 6)[0], 255);
  EXPECT_EQ(img.at(3, 6)[0], 255);
  EXPECT_EQ(img.at(4, 6)[0], 0);
  EXPECT_EQ(text_width_px("AB", 2), 22);
}

TEST(Render, SnapshotRecorderWritesEventsAndContactSheet) {
  const fs::path dir = temp_dir("snaps");
  SnapshotRecorder rec(dir.string());
  DemoSceneParams p;
  rec.capture("START", 0.0, demo_scene([] { DemoSceneParams q; q.aircraft_behind_m = 60; return q; }()));
  const auto impact = rec.capture("impact", 12.0, demo_scene(p));
  ASSERT_EQ(impact.size(), 2u);
  EXPECT_EQ(impact[0], "snapshots/01_impact_side.png");
  EXPECT_EQ(impact[1], "snapshots/01_impact_chase.png");
  p.aircraft_behind_m = -1.0;
  p.bulge_m = 1.0;
  rec.capture("impact+0.5s", 12.5, demo_scene(p));
  rec.capture("END", 20.0, demo_scene(p));
  const std::string sheet = rec.write_contact_sheet();
  EXPECT_EQ(sheet, "snapshots/contact_sheet.png");
  ASSERT_EQ(rec.paths().size(), 9u);
  for (const std::string& rel : rec.paths()) {
    EXPECT_FALSE(fs::path(rel).is_absolute()) << rel;
    ASSERT_TRUE(fs::exists(dir / rel)) << rel;
  }
  const Image sheet_img = read_png((dir / sheet).string());
  // 2 columns x 4 rows of 640x360 tiles with 4 px gaps.
  EXPECT_EQ(sheet_img.width, 2 * 640 + 3 * 4);
  EXPECT_EQ(sheet_img.height, 4 * 360 + 5 * 4);
  // Row 2 (impact side) tile holds the net colour.
  const Image side = read_png((dir / impact[0]).string());
  const Image tile = downscale(side, 2);
  int net_px = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x) {
      const std::uint8_t* a = sheet_img.at(4 + x, 4 + 364 + y);
      const std::uint8_t* b = tile.at(x, y);
      ASSERT_TRUE(a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) << "tile pixel " << x << "," << y;
      net_px += is_net(a);
    }
  EXPECT_GT(net_px, 500);
  fs::remove_all(dir);
}

TEST(Png, ReadRejectsTruncatedAndNonPngFilesNamingThePath) {
  const fs::path dir = temp_dir("png");
  Image img(64, 32);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>(i * 7);
  const std::vector<std::uint8_t> bytes = encode_png(img);
  const fs::path good = dir / "good.png", cut = dir / "cut.png", txt = dir / "text.png";
  std::ofstream(good, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size() / 2));
  std::ofstream(txt) << "not a png at all";
  EXPECT_EQ(read_png(good.string()).rgb, img.rgb);
  for (const fs::path& bad : {cut, txt, dir / "missing.png"}) {
    try {
      read_png(bad.string());
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(write_png((dir / "no_such_dir" / "x.png").string(), img), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Png, CompressionLevelsDecodeToTheSamePixels) {
  Renderer r(RenderOptions{320, 180, true, true});
  const Image img = r.render(demo_scene(), side_camera(demo_scene()));
  const fs::path dir = temp_dir("lvl");
  std::size_t size0 = 0, size9 = 0;
  for (int lvl : {0, 1, 6, 9}) {
    const fs::path f = dir / ("l" + std::to_string(lvl) + ".png");
    write_png(f.string(), img, PngOptions{lvl});
    EXPECT_EQ(read_png(f.string()).rgb, img.rgb) << "level " << lvl;
    if (lvl == 0) size0 = fs::file_size(f);
    if (lvl == 9) size9 = fs::file_size(f);
  }
  EXPECT_LT(size9 * 4, size0) << "level 9 should compress this flat image well";
  fs::remove_all(dir);
}
