// The renderer, checked on the decoded pixels of its PNG / GIF bytes.
//
// Most tests fix the view: view_half_size_m = 45 on a 900 x 900 image gives 10 px per metre with
// the ego's step-0 position (the view centre) at pixel corner (450, 450); a world point (x, y)
// lands at pixel (450 + 10 x, 450 - 10 y), y up. Interior points of filled shapes keep their exact
// fill colour through the 3x supersampling (a block of identical pixels averages to itself).
#include <gd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/vec2.h"
#include "interacttraj/viz/render.h"
#include "decoded_image.h"
#include "test_util/paths.h"
#include "test_util/scene_builder.h"

namespace itraj::viz {
namespace {

using scene::AgentType;
using scene::Scene;
using test::SceneBuilder;

using test::decode_gif;
using test::decode_png;
using test::Image;
using test::pixel;

int max_channel_diff(Rgb a, Rgb b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }

::testing::AssertionResult color_near(Rgb got, Rgb want, int tol = 2) {
  if (max_channel_diff(got, want) <= tol) return ::testing::AssertionSuccess();
  char buf[96];
  std::snprintf(buf, sizeof(buf), "got #%02X%02X%02X, want #%02X%02X%02X (tolerance %d)", got.r, got.g, got.b, want.r,
                want.g, want.b, tol);
  return ::testing::AssertionFailure() << buf;
}

/// Ego at the origin heading +x at 5 m/s; a vehicle at (-20, 7) heading +x at 5 m/s; a standing
/// pedestrian at (20, -25); one straight lane along y = -10.05 (the .05 puts its centreline on the
/// centre of pixel row 550, so the 1.5-px stroke covers that row fully). 50 steps at 0.1 s.
Scene test_scene() {
  Scene s = SceneBuilder(50, 0.1)
                .straight_agent({0, 0}, 0.0, 5.0)
                .straight_agent({-20, 7}, 0.0, 5.0)
                .straight_agent({20, -25}, 0.0, 0.0, AgentType::kPedestrian, 0.8, 0.8)
                .lane(1, {{-50, -10.05}, {50, -10.05}})
                .build();
  s.frame = scene::FrameKind::kEgoAtWindowStart;
  return s;
}

RenderOptions fixed_view() {
  RenderOptions o;
  o.view_half_size_m = 45.0;  // 900 px / 90 m = 10 px per metre
  return o;
}

TEST(Viewport, FixedViewMapsWorldToPixelsWithYUp) {
  const Viewport vp = make_viewport(test_scene(), fixed_view());
  EXPECT_DOUBLE_EQ(vp.pixels_per_m, 10.0);
  const geometry::Vec2 p = vp.to_pixel({-20, 7});
  EXPECT_DOUBLE_EQ(p.x, 450.0 - 200.0);
  EXPECT_DOUBLE_EQ(p.y, 450.0 - 70.0);  // +y is up: above the centre
}

TEST(Viewport, FitCoversTheAgentsWithAMargin) {
  // Bounding box of every valid position, each widened by half the agent's longer side:
  //   ego 0 -> 24.5 m along y = 0 (r = 2.25), vehicle from (-20, 7) to (4.5, 7) (r = 2.25),
  //   pedestrian standing at (20, -25) (r = 0.4):
  //   x in [-22.25, 26.75] (49 m), y in [-25.4, 9.25] (34.65 m).
  // Square image: half extent = max(49, 34.65) / 2 + 6 m margin = 30.5 m, centred on the box
  // centre (2.25, -8.075).
  const Viewport vp = make_viewport(test_scene(), RenderOptions{});
  EXPECT_NEAR(vp.pixels_per_m, 450.0 / 30.5, 1e-9);
  EXPECT_NEAR(vp.center_m.x, 2.25, 1e-9);
  EXPECT_NEAR(vp.center_m.y, -8.075, 1e-9);
}

TEST(RenderPng, DrawsEgoVehiclesPedestriansLaneAndBackground) {
  RenderOptions o = fixed_view();
  o.box_step = 0;  // boxes at their step-0 positions
  const std::vector<uint8_t> png = render_png_bytes(test_scene(), o);
  const Image im = decode_png(png);
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(gdImageSX(im.get()), 900);
  EXPECT_EQ(gdImageSY(im.get()), 900);
  const Palette pal;
  // Ego box centre (0, 0) -> pixel (450, 450); its heading chevron starts 0.45 m ahead (4.5 px).
  EXPECT_TRUE(color_near(pixel(im, 450, 450), pal.ego));
  // The other vehicle's centre (-20, 7) -> pixel (250, 380).
  EXPECT_TRUE(color_near(pixel(im, 250, 380), pal.vehicle));
  // The pedestrian's centre (20, -25) -> pixel (650, 700).
  EXPECT_TRUE(color_near(pixel(im, 650, 700), pal.pedestrian));
  // On the lane centreline, x = -30 (between two direction chevrons at -41.7 and -25).
  EXPECT_TRUE(color_near(pixel(im, 150, 550), pal.lane_centerline));
  // 1.5 m beside the centreline: the 3.8-m road surface.
  EXPECT_TRUE(color_near(pixel(im, 150, 565), pal.road_surface));
  // (30, 30) -> (750, 150): nothing there.
  EXPECT_TRUE(color_near(pixel(im, 750, 150), pal.background, 0));
}

TEST(RenderPng, StillShowsFinalBoxesAndFadingTrails) {
  const std::vector<uint8_t> png = render_png_bytes(test_scene(), fixed_view());  // box_step = last
  const Image im = decode_png(png);
  ASSERT_NE(im, nullptr);
  const Palette pal;
  // Step 49: the ego is at x = 24.5 -> pixel 695; the vehicle at (4.5, 7) -> (495, 380).
  EXPECT_TRUE(color_near(pixel(im, 695, 450), pal.ego));
  EXPECT_TRUE(color_near(pixel(im, 495, 380), pal.vehicle));
  // The ego's trail: at its start (x = 0.05) and near its end (x = 22.05, outside the final box
  // whose rear is at 22.25). Both are ego-tinted but not the full ego colour, the older paler.
  const Rgb old_trail = pixel(im, 450, 450), new_trail = pixel(im, 670, 450);
  EXPECT_FALSE(color_near(old_trail, pal.ego, 8));
  EXPECT_FALSE(color_near(old_trail, pal.background, 8));
  EXPECT_GT(max_channel_diff(old_trail, pal.ego), max_channel_diff(new_trail, pal.ego));
  // The trail is drawn at mix(background, ego, 0.2 + 0.8 t / 49) for its segment t: t = 1 here.
  const double f = 0.2 + 0.8 / 49.0;
  const Rgb want{static_cast<uint8_t>(std::lround(pal.background.r + (pal.ego.r - pal.background.r) * f)),
                 static_cast<uint8_t>(std::lround(pal.background.g + (pal.ego.g - pal.background.g) * f)),
                 static_cast<uint8_t>(std::lround(pal.background.b + (pal.ego.b - pal.background.b) * f))};
  EXPECT_TRUE(color_near(old_trail, want));
}

TEST(RenderPng, WorksInAnyFrame) {
  // The same scene in a source frame: rotated by +90 degrees and moved to (1000, -2000). The view
  // is centred on the ego and not rotated, so the vehicle at (-20, 7) relative to the ego is now at
  // (-7, -20) relative to it -> pixel (380, 650).
  Scene s = test_scene();
  s.frame = scene::FrameKind::kSource;
  const geometry::Vec2 shift{1000, -2000};
  for (scene::Agent& a : s.agents) {
    for (scene::AgentState& st : a.states) {
      const geometry::Vec2 p = geometry::rotate(st.position(), geometry::kPi / 2) + shift;
      st.x_m = p.x;
      st.y_m = p.y;
      st.heading_rad = geometry::wrap_angle(st.heading_rad + geometry::kPi / 2);
    }
  }
  for (scene::Lane& l : s.map.lanes) {
    for (geometry::Vec2& p : l.centerline) p = geometry::rotate(p, geometry::kPi / 2) + shift;
  }
  RenderOptions o = fixed_view();
  o.box_step = 0;
  const Image im = decode_png(render_png_bytes(s, o));
  ASSERT_NE(im, nullptr);
  const Palette pal;
  EXPECT_TRUE(color_near(pixel(im, 450, 450), pal.ego));
  EXPECT_TRUE(color_near(pixel(im, 380, 650), pal.vehicle));
  EXPECT_TRUE(color_near(pixel(im, 750, 150), pal.background, 0));
}

TEST(RenderPng, OverlayIsDrawnDashed) {
  // Overlay: one vehicle along y = +20 (pixel row 250), from x = -40 to -15.5 over the window.
  const Scene base = test_scene();
  Scene overlay = SceneBuilder(50, 0.1).straight_agent({-40, 20}, 0.0, 5.0).build();
  overlay.frame = base.frame;
  const Image im = decode_png(render_png_bytes(base, fixed_view(), &overlay));
  ASSERT_NE(im, nullptr);
  const Palette pal;
  // Along the path from x = -38 to -20 (pixels 70..250), away from the final box at -15.5 +- 2.25:
  // dashes of the overlay colour alternate with gaps showing the background.
  int on = 0, gap = 0;
  for (int x = 70; x < 250; ++x) {
    const Rgb p = pixel(im, x, 250);
    if (color_near(p, pal.overlay, 4)) ++on;
    if (color_near(p, pal.background, 0)) ++gap;
  }
  EXPECT_GT(on, 40);
  EXPECT_GT(gap, 20);
  // Its final box (-15.5, 20) -> (295, 250) is outlined only: the inside shows the background.
  EXPECT_TRUE(color_near(pixel(im, 295, 246), pal.background, 0));
}

TEST(RenderPng, OverlayInAnotherFrameKindIsRejected) {
  const Scene base = test_scene();
  Scene overlay = base;
  overlay.frame = scene::FrameKind::kSource;
  EXPECT_THROW((void)render_png_bytes(base, fixed_view(), &overlay), Error);
}

// ---- GIF ----

struct GifInfo {
  int width = 0, height = 0;
  int frames = 0;
  std::vector<int> delays_cs;  // one per graphic control extension
  bool loops_forever = false;
};

/// Walks the GIF block structure (GIF89a spec): header, logical screen descriptor, optional global
/// colour table, then extensions (0x21), image descriptors (0x2C) and the trailer (0x3B).
GifInfo parse_gif(const std::vector<uint8_t>& b) {
  GifInfo g;
  if (b.size() < 13 || std::string(b.begin(), b.begin() + 6) != "GIF89a") {
    ADD_FAILURE() << "not a GIF89a";
    return g;
  }
  auto u16 = [&](size_t i) { return b[i] | (b[i + 1] << 8); };
  g.width = u16(6);
  g.height = u16(8);
  size_t i = 13;
  if (b[10] & 0x80) i += 3u * (1u << ((b[10] & 7) + 1));
  auto skip_sub_blocks = [&] {
    while (i < b.size() && b[i] != 0) i += b[i] + 1u;
    ++i;
  };
  while (i < b.size()) {
    const uint8_t tag = b[i++];
    if (tag == 0x3B) return g;
    if (tag == 0x21) {
      const uint8_t label = b[i++];
      if (label == 0xF9 && b[i] == 4) g.delays_cs.push_back(u16(i + 2));
      if (label == 0xFF && b[i] == 11 && std::string(b.begin() + i + 1, b.begin() + i + 12) == "NETSCAPE2.0") {
        g.loops_forever = b[i + 12] == 3 && u16(i + 14) == 0;
      }
      skip_sub_blocks();
    } else if (tag == 0x2C) {
      ++g.frames;
      const uint8_t packed = b[i + 8];
      i += 9;
      if (packed & 0x80) i += 3u * (1u << ((packed & 7) + 1));
      ++i;  // LZW minimum code size
      skip_sub_blocks();
    } else {
      ADD_FAILURE() << "unexpected GIF block 0x" << std::hex << int(tag) << " at byte " << std::dec << i - 1;
      return g;
    }
  }
  ADD_FAILURE() << "GIF has no trailer";
  return g;
}

TEST(RenderGif, OneFramePerStepAtTheScenesRate) {
  RenderOptions o = fixed_view();
  o.width_px = o.height_px = 300;  // 300 px / 90 m: the ego's step-0 centre is at (150, 150)
  const std::vector<uint8_t> gif = render_gif_bytes(test_scene(), o);
  const GifInfo g = parse_gif(gif);
  EXPECT_EQ(g.width, 300);
  EXPECT_EQ(g.height, 300);
  EXPECT_EQ(g.frames, 50);
  ASSERT_EQ(g.delays_cs.size(), 50u);
  for (int d : g.delays_cs) EXPECT_EQ(d, 10);  // dt = 0.1 s = 10 hundredths
  EXPECT_TRUE(g.loops_forever);
  // gd decodes the first frame: the boxes at step 0, the ego in its exact palette colour.
  const Image first = decode_gif(gif);
  ASSERT_NE(first, nullptr);
  EXPECT_TRUE(color_near(pixel(first, 150, 150), Palette{}.ego, 0));
  // (30, -5) -> (250, 167): nothing there (at 300 px the caption panel covers the top rows).
  EXPECT_TRUE(color_near(pixel(first, 250, 167), Palette{}.background, 0));
}

TEST(RenderGif, StrideSkipsStepsAndLengthensTheDelay) {
  RenderOptions o = fixed_view();
  o.width_px = o.height_px = 200;
  o.gif_step_stride = 2;
  const GifInfo g = parse_gif(render_gif_bytes(test_scene(), o));
  EXPECT_EQ(g.frames, 25);  // steps 0, 2, ..., 48
  ASSERT_EQ(g.delays_cs.size(), 25u);
  EXPECT_EQ(g.delays_cs.front(), 20);
}

// ---- files and errors ----

std::vector<uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(RenderFile, ChoosesTheFormatByExtension) {
  const std::string dir = test::make_temp_dir("viz");
  RenderOptions o = fixed_view();
  o.width_px = o.height_px = 200;
  render_file(test_scene(), dir + "/a.PNG", o);
  render_file(test_scene(), dir + "/a.gif", o);
  const std::vector<uint8_t> png = read_all(dir + "/a.PNG"), gif = read_all(dir + "/a.gif");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');  // \x89PNG
  EXPECT_EQ(std::string(gif.begin(), gif.begin() + 6), "GIF89a");
  const Image im = decode_png(png);
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(gdImageSX(im.get()), 200);
  EXPECT_EQ(format_for_path("x/y.Gif"), ImageFormat::kGif);
}

TEST(RenderFile, UnknownExtensionNamesIt) {
  try {
    (void)format_for_path("out/scene.jpg");
    FAIL() << "expected itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(".jpg"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)format_for_path("out.d/scene"), Error);  // the dot is in a directory name
}

TEST(RenderFile, UnwritablePathNamesThePath) {
  const std::string path = "/nonexistent-dir-for-viz-test/scene.png";
  try {
    render_png(test_scene(), path, fixed_view());
    FAIL() << "expected itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RenderErrors, EmptySceneAndBadOptionsAreNamed) {
  Scene empty = test_scene();
  empty.agents.clear();
  try {
    (void)render_png_bytes(empty, fixed_view());
    FAIL() << "expected itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no agents"), std::string::npos) << e.what();
  }
  RenderOptions o = fixed_view();
  o.width_px = 0;
  try {
    (void)render_png_bytes(test_scene(), o);
    FAIL() << "expected itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("width_px"), std::string::npos) << e.what();
  }
  o = fixed_view();
  o.view_half_size_m = -1;
  EXPECT_THROW((void)render_png_bytes(test_scene(), o), Error);
}

}  // namespace
}  // namespace itraj::viz
