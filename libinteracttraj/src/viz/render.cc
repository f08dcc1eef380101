// Drawing (viz/render.h): options, the viewport and the Renderer; encoding is in encode.cc and
// file output in image_file.cc.
#include "interacttraj/viz/render.h"

#include <gd.h>
#include <gdfontmb.h>
#include <gdfonts.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "interacttraj/core/error.h"
#include "interacttraj/geometry/polyline.h"
#include "viz/canvas.h"
#include "viz/renderer.h"

namespace itraj::viz {

using detail::Canvas;
using detail::Cap;
using detail::gd_color;
using detail::mix;
using detail::Renderer;
using geometry::Vec2;
using scene::Agent;
using scene::AgentState;
using scene::AgentType;
using scene::Scene;

// ---- options and viewport ---------------------------------------------------------------------

void RenderOptions::validate() const {
  ITRAJ_CHECK(width_px >= 16 && width_px <= 8192, "RenderOptions.width_px must be in [16, 8192], found %d", width_px);
  ITRAJ_CHECK(height_px >= 16 && height_px <= 8192, "RenderOptions.height_px must be in [16, 8192], found %d",
              height_px);
  ITRAJ_CHECK(std::isfinite(view_half_size_m) && view_half_size_m >= 0.0,
              "RenderOptions.view_half_size_m must be >= 0 (0 = fit), found %g", view_half_size_m);
  ITRAJ_CHECK(std::isfinite(fit_radius_m) && fit_radius_m > 0.0, "RenderOptions.fit_radius_m must be > 0, found %g",
              fit_radius_m);
  ITRAJ_CHECK(std::isfinite(lane_width_m) && lane_width_m > 0.0, "RenderOptions.lane_width_m must be > 0, found %g",
              lane_width_m);
  ITRAJ_CHECK(box_step >= -1, "RenderOptions.box_step must be >= -1 (-1 = last step), found %d", box_step);
  ITRAJ_CHECK(supersample >= 1 && supersample <= 4, "RenderOptions.supersample must be in [1, 4], found %d",
              supersample);
  ITRAJ_CHECK(gif_step_stride >= 1, "RenderOptions.gif_step_stride must be >= 1, found %d", gif_step_stride);
}

Vec2 Viewport::to_pixel(Vec2 w) const {
  return {0.5 * width_px + (w.x - center_m.x) * pixels_per_m, 0.5 * height_px - (w.y - center_m.y) * pixels_per_m};
}

namespace {

const AgentState* first_valid(const Agent& a) {
  for (const AgentState& s : a.states) {
    if (s.valid) return &s;
  }
  return nullptr;
}

Vec2 view_center(const Scene& scene) {
  if (const AgentState* s = first_valid(scene.ego())) return s->position();
  // No valid ego state at all: the mean of the agents' first valid positions.
  Vec2 sum;
  int n = 0;
  for (const Agent& a : scene.agents) {
    if (const AgentState* s = first_valid(a)) {
      sum = sum + s->position();
      ++n;
    }
  }
  return n > 0 ? sum / n : Vec2{};
}

// The view fits every valid position (box radius included) of the agents whose first valid
// position lies within fit_radius_m of the ego's: their bounding box, centred, so that vehicles
// that drive 100 m in a window stay in the picture.
struct Fit {
  Vec2 center;
  double half = 0.0;
};

Fit fitted_view(const Scene& scene, Vec2 c, const RenderOptions& o) {
  double x0 = c.x, x1 = c.x, y0 = c.y, y1 = c.y;
  for (const Agent& a : scene.agents) {
    const AgentState* s0 = first_valid(a);
    if (!s0 || geometry::distance(s0->position(), c) > o.fit_radius_m) continue;
    const double r = 0.5 * std::max(a.length_m, a.width_m);
    for (const AgentState& s : a.states) {
      if (!s.valid) continue;
      x0 = std::min(x0, s.x_m - r);
      x1 = std::max(x1, s.x_m + r);
      y0 = std::min(y0, s.y_m - r);
      y1 = std::max(y1, s.y_m + r);
    }
  }
  Fit f;
  f.center = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  const double aspect = static_cast<double>(o.width_px) / o.height_px;
  // Half extent along the shorter image side that shows the whole box.
  double half = std::max(0.5 * (y1 - y0), 0.5 * (x1 - x0) / aspect);
  if (aspect < 1.0) half = std::max(0.5 * (x1 - x0), 0.5 * (y1 - y0) * aspect);
  f.half = std::clamp(half + 6.0, 20.0, o.fit_radius_m + 60.0);
  return f;
}

}  // namespace

Viewport make_viewport(const Scene& scene, const RenderOptions& o) {
  o.validate();
  scene::validate(scene, "viz: scene '" + scene.provenance.scenario_id + "'");
  Viewport vp;
  vp.width_px = o.width_px;
  vp.height_px = o.height_px;
  vp.center_m = view_center(scene);
  double half = o.view_half_size_m;
  if (half <= 0.0) {
    const Fit fit = fitted_view(scene, vp.center_m, o);
    vp.center_m = fit.center;
    half = fit.half;
  }
  vp.pixels_per_m = 0.5 * std::min(o.width_px, o.height_px) / half;
  return vp;
}

// ---- the renderer -----------------------------------------------------------------------------

namespace {

/// Darker edge for a fill colour, lighter tint for the heading chevron.
Rgb outline_of(Rgb c) { return mix(c, Rgb{0x10, 0x14, 0x18}, 0.45); }
Rgb tint_of(Rgb c) { return mix(c, Rgb{0xFF, 0xFF, 0xFF}, 0.55); }

struct Bounds {
  double x0, y0, x1, y1;
  [[nodiscard]] bool overlaps(const std::vector<Vec2>& pts) const {
    if (pts.empty()) return false;
    double ax0 = pts[0].x, ax1 = pts[0].x, ay0 = pts[0].y, ay1 = pts[0].y;
    for (const Vec2& p : pts) {
      ax0 = std::min(ax0, p.x);
      ax1 = std::max(ax1, p.x);
      ay0 = std::min(ay0, p.y);
      ay1 = std::max(ay1, p.y);
    }
    return ax1 >= x0 && ax0 <= x1 && ay1 >= y0 && ay0 <= y1;
  }
};

/// Cap the supersampled canvas at ~48 Mpx (~190 MB) so huge outputs degrade to less antialiasing.
int effective_supersample(const RenderOptions& o) {
  int ss = o.supersample;
  while (ss > 1 && static_cast<double>(o.width_px) * o.height_px * ss * ss > 48e6) --ss;
  return ss;
}

struct Counts {
  int vehicles = 0, pedestrians = 0, cyclists = 0, others = 0;
};

Counts count_agents(const Scene& s) {
  Counts c;
  for (const Agent& a : s.agents) {
    switch (a.type) {
      case AgentType::kVehicle:
        ++c.vehicles;
        break;
      case AgentType::kPedestrian:
        ++c.pedestrians;
        break;
      case AgentType::kCyclist:
        ++c.cyclists;
        break;
      default:
        ++c.others;
        break;
    }
  }
  return c;
}

std::string plural(int n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

std::string fixed1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

}  // namespace

class detail::Renderer::Impl {
 public:
  Impl(const Scene& scene, const RenderOptions& o, const Scene* overlay)
      : scene_(scene),
        o_(o),
        pal_(o.palette),
        overlay_(overlay),
        vp_(make_viewport(scene, o)),
        ss_(effective_supersample(o)) {
    if (overlay_) {
      scene::validate(*overlay_, "viz: overlay scene '" + overlay_->provenance.scenario_id + "'");
      ITRAJ_CHECK(overlay_->frame == scene_.frame,
                  "viz: overlay scene '%s' is in frame kind %d, the scene in %d (both must share "
                  "one frame)",
                  overlay_->provenance.scenario_id.c_str(), static_cast<int>(overlay_->frame),
                  static_cast<int>(scene_.frame));
    }
    ppm_ = vp_.pixels_per_m;
    const double margin = std::max(o_.lane_width_m, 5.0);
    view_ = {vp_.center_m.x - vp_.half_width_m() - margin, vp_.center_m.y - vp_.half_height_m() - margin,
             vp_.center_m.x + vp_.half_width_m() + margin, vp_.center_m.y + vp_.half_height_m() + margin};
  }

  [[nodiscard]] int supersample() const { return ss_; }
  [[nodiscard]] const Viewport& viewport() const { return vp_; }

  /// Background and map (everything that does not change over the window), supersampled.
  [[nodiscard]] Canvas draw_static() const {
    Canvas c(vp_.width_px * ss_, vp_.height_px * ss_);
    c.clear(pal_.background);
    draw_map(c);
    return c;
  }

  /// Signals at `step`, trails over [0, trail_end] and boxes at `step` (supersampled canvas).
  /// still: boxes of agents invalid at `step` are drawn faded at their last valid step.
  void draw_dynamic(Canvas& c, int step, int trail_end, bool still) const {
    draw_signals(c, step);
    const int fade_end = std::max(trail_end, 1);
    auto trail_of = [&](const Agent& a, Rgb col, double width_px) {
      draw_trail(c, a, col, width_px, trail_end, fade_end);
    };
    const double w = std::clamp(0.45 * ppm_, 1.5, 4.0);
    for (size_t i = 0; i < scene_.agents.size(); ++i) {
      if (static_cast<int>(i) != scene_.ego_index) trail_of(scene_.agents[i], color_of(scene_.agents[i]), w);
    }
    trail_of(scene_.ego(), pal_.ego, w * 1.35);
    if (overlay_) {
      for (const Agent& a : overlay_->agents) draw_overlay_trail(c, a, trail_end);
    }
    for (size_t i = 0; i < scene_.agents.size(); ++i) {
      if (static_cast<int>(i) != scene_.ego_index) draw_box_at(c, scene_.agents[i], step, still, false);
    }
    draw_box_at(c, scene_.ego(), step, still, true);
    if (overlay_) {
      for (const Agent& a : overlay_->agents) {
        if (step < overlay_->num_steps && a.states[static_cast<size_t>(step)].valid) {
          draw_overlay_box(c, a, a.states[static_cast<size_t>(step)]);
        }
      }
    }
  }

  /// Labels, caption, legend and scale bar on the final-size canvas. time_s < 0: no clock.
  void draw_annotations(Canvas& c, int step, bool still, double time_s) const {
    if (o_.show_labels) draw_labels(c, step, still);
    if (o_.show_caption) draw_caption(c, time_s);
    if (o_.show_legend) draw_legend(c);
    if (o_.show_scale_bar) draw_scale_bar(c);
  }

  [[nodiscard]] Canvas render_still() const {
    Canvas big = draw_static();
    draw_dynamic(big, box_step(), scene_.num_steps - 1, /*still=*/true);
    Canvas out = big.downsample(ss_);
    draw_annotations(out, box_step(), /*still=*/true, -1.0);
    return out;
  }

  [[nodiscard]] int box_step() const {
    return o_.box_step < 0 ? scene_.num_steps - 1 : std::min(o_.box_step, scene_.num_steps - 1);
  }

  /// Every colour drawn exactly (not only as an antialiased mix), for the GIF palette.
  [[nodiscard]] std::vector<Rgb> key_colors() const {
    std::vector<Rgb> k = {pal_.background,
                          pal_.road_surface,
                          pal_.lane_centerline,
                          pal_.road_line_white,
                          pal_.road_line_yellow,
                          pal_.road_line_unknown,
                          pal_.road_edge,
                          pal_.stop_sign,
                          pal_.signal_stop,
                          pal_.signal_caution,
                          pal_.signal_go,
                          pal_.signal_unknown,
                          pal_.overlay,
                          pal_.text,
                          pal_.panel};
    for (Rgb a : {pal_.ego, pal_.vehicle, pal_.pedestrian, pal_.cyclist, pal_.other_agent}) {
      k.push_back(a);
      k.push_back(outline_of(a));
      k.push_back(tint_of(a));
    }
    return k;
  }

 private:
  // metres -> supersampled pixels; final pixels -> supersampled pixels; world -> supersampled.
  [[nodiscard]] double m(double metres) const { return metres * ppm_ * ss_; }
  [[nodiscard]] double px(double final_px) const { return final_px * ss_; }
  [[nodiscard]] Vec2 at(Vec2 w) const { return vp_.to_pixel(w) * static_cast<double>(ss_); }
  [[nodiscard]] std::vector<Vec2> at(const std::vector<Vec2>& w, bool simplified = true) const {
    std::vector<Vec2> out(w.size());
    for (size_t i = 0; i < w.size(); ++i) out[i] = at(w[i]);
    return simplified ? detail::simplify(out, 0.35) : out;
  }

  [[nodiscard]] Rgb color_of(const Agent& a) const {
    switch (a.type) {
      case AgentType::kVehicle:
        return pal_.vehicle;
      case AgentType::kPedestrian:
        return pal_.pedestrian;
      case AgentType::kCyclist:
        return pal_.cyclist;
      default:
        return pal_.other_agent;
    }
  }

  // ---- map ----

  void draw_map(Canvas& c) const {
    const scene::Map& map = scene_.map;
    if (o_.draw_road_surface) {
      const int road = gd_color(pal_.road_surface);
      for (const scene::Lane& l : map.lanes) {
        if (l.centerline.size() < 2 || !view_.overlaps(l.centerline)) continue;
        const double w = l.type == scene::LaneType::kBikeLane ? 0.5 * o_.lane_width_m : o_.lane_width_m;
        c.stroke(at(l.centerline), m(w), road, Cap::kRound);
      }
    }
    for (const scene::Area& a : map.areas) {
      if (a.polygon.size() < 3 || !view_.overlaps(a.polygon)) continue;
      const std::vector<Vec2> poly = at(a.polygon, false);
      switch (a.type) {
        case scene::AreaType::kCrosswalk: {
          c.fill_polygon(poly, gd_color(pal_.crosswalk, 0.28));
          const int period = static_cast<int>(std::lround(px(std::clamp(0.9 * ppm_, 5.0, 14.0))));
          c.hatch_polygon(poly, gd_color(pal_.crosswalk, 0.75), period, std::max(1, period * 2 / 5));
          c.stroke_closed(poly, px(1.0), gd_color(mix(pal_.crosswalk, pal_.road_surface, 0.25)));
          break;
        }
        case scene::AreaType::kSpeedBump:
          c.fill_polygon(poly, gd_color(pal_.speed_bump, 0.7));
          break;
        case scene::AreaType::kDriveway:
          c.fill_polygon(poly, gd_color(pal_.driveway, 0.6));
          break;
      }
    }
    const double edge_w = px(std::clamp(0.25 * ppm_, 1.5, 3.0));
    for (const scene::RoadEdge& e : map.road_edges) {
      if (e.polyline.size() < 2 || !view_.overlaps(e.polyline)) continue;
      c.stroke(at(e.polyline), edge_w, gd_color(pal_.road_edge), Cap::kRound);
    }
    for (const scene::RoadLine& l : map.road_lines) {
      if (l.polyline.size() < 2 || !view_.overlaps(l.polyline)) continue;
      draw_road_line(c, l);
    }
    draw_centerlines(c);
    for (const scene::StopSign& s : map.stop_signs) {
      if (!view_.overlaps({s.position})) continue;
      draw_stop_sign(c, s.position);
    }
  }

  void draw_road_line(Canvas& c, const scene::RoadLine& l) const {
    using T = scene::RoadLineType;
    const double single_w = px(std::clamp(0.15 * ppm_, 1.2, 2.5));
    const double double_w = px(std::clamp(0.12 * ppm_, 1.0, 2.0));
    const double on = std::max(m(3.0), px(4.0)), off = std::max(m(5.0), px(5.0));
    const Rgb white = pal_.road_line_white, yellow = pal_.road_line_yellow;
    // Offset of each line of a double line from the polyline, metres (at least 1.5 px, so a
    // visible gap stays between the two).
    const double half_gap_m = std::max(0.15, 1.5 / ppm_);
    auto line = [&](double offset_m, Rgb col, bool broken) {
      const double w = offset_m == 0.0 ? single_w : double_w;
      std::vector<Vec2> world = offset_m == 0.0 ? l.polyline : detail::offset_polyline(l.polyline, offset_m);
      const std::vector<Vec2> p = at(world);
      if (broken) {
        c.stroke_dashed(p, w, gd_color(col), on, off);
      } else {
        c.stroke(p, w, gd_color(col), Cap::kButt);
      }
    };
    switch (l.type) {
      case T::kBrokenSingleWhite:
        line(0, white, true);
        break;
      case T::kSolidSingleWhite:
        line(0, white, false);
        break;
      case T::kSolidDoubleWhite:
        line(half_gap_m, white, false);
        line(-half_gap_m, white, false);
        break;
      case T::kBrokenSingleYellow:
        line(0, yellow, true);
        break;
      case T::kBrokenDoubleYellow:
        line(half_gap_m, yellow, true);
        line(-half_gap_m, yellow, true);
        break;
      case T::kSolidSingleYellow:
        line(0, yellow, false);
        break;
      case T::kSolidDoubleYellow:
        line(half_gap_m, yellow, false);
        line(-half_gap_m, yellow, false);
        break;
      case T::kPassingDoubleYellow:
        line(half_gap_m, yellow, false);
        line(-half_gap_m, yellow, true);
        break;
      case T::kUnknown:
      default: {
        const std::vector<Vec2> p = at(l.polyline);
        c.stroke(p, px(1.0), gd_color(pal_.road_line_unknown), Cap::kButt);
      }
    }
  }

  void draw_centerlines(Canvas& c) const {
    const int col = gd_color(pal_.lane_centerline);
    const double w = px(std::clamp(0.15 * ppm_, 1.0, 1.6));
    const double spacing_m = std::max(15.0, 90.0 / ppm_);
    const double size_m = std::clamp(0.9, 3.0 / ppm_, 7.0 / ppm_);
    for (const scene::Lane& l : scene_.map.lanes) {
      if (l.centerline.size() < 2 || !view_.overlaps(l.centerline)) continue;
      c.stroke(at(l.centerline), w, col, Cap::kButt);
      const double len = geometry::polyline_length(l.centerline);
      if (len < 2.0 * size_m) continue;
      // Direction chevrons: one in the middle of a short lane, else every spacing_m.
      const int n = std::max(1, static_cast<int>(len / spacing_m));
      for (int k = 0; k < n; ++k) {
        const double s = len * (k + 0.5) / n;
        const geometry::PolylinePose pose = geometry::interpolate_at(l.centerline, s);
        const Vec2 f = geometry::rotate({1, 0}, pose.heading_rad), left = geometry::rotate({0, 1}, pose.heading_rad);
        const Vec2 tip = pose.point + f * (0.5 * size_m);
        const Vec2 back = pose.point - f * (0.5 * size_m);
        c.stroke({at(back + left * (0.6 * size_m)), at(tip), at(back - left * (0.6 * size_m))}, w, col, Cap::kRound);
      }
    }
  }

  void draw_stop_sign(Canvas& c, Vec2 p) const {
    const double r = std::max(m(1.0), px(4.0));
    std::vector<Vec2> oct;
    for (int k = 0; k < 8; ++k) {
      const double a = geometry::kPi / 8.0 + k * geometry::kPi / 4.0;
      oct.push_back(at(p) + Vec2{std::cos(a), std::sin(a)} * r);
    }
    c.fill_polygon(oct, gd_color(pal_.stop_sign));
    c.stroke_closed(oct, px(1.0), gd_color(Rgb{0xFF, 0xFF, 0xFF}));
  }

  void draw_signals(Canvas& c, int step) const {
    if (scene_.signals.empty() || step < 0 || step >= static_cast<int>(scene_.signals.size())) return;
    using S = scene::SignalState;
    const double r = std::max(m(0.6), px(3.5));
    for (const scene::SignalLaneState& s : scene_.signals[static_cast<size_t>(step)]) {
      if (!view_.overlaps({s.stop_point})) continue;
      Rgb col = pal_.signal_unknown;
      switch (s.state) {
        case S::kArrowStop:
        case S::kStop:
        case S::kFlashingStop:
          col = pal_.signal_stop;
          break;
        case S::kArrowCaution:
        case S::kCaution:
        case S::kFlashingCaution:
          col = pal_.signal_caution;
          break;
        case S::kArrowGo:
        case S::kGo:
          col = pal_.signal_go;
          break;
        default:
          break;
      }
      c.fill_circle(at(s.stop_point), r, gd_color(outline_of(col)));
      c.fill_circle(at(s.stop_point), r - px(1.0), gd_color(col));
    }
  }

  // ---- agents ----

  /// Trail segments up to step `end`, older ones fainter (mixed towards the background).
  void draw_trail(Canvas& c, const Agent& a, Rgb col, double width_px, int end, int fade_end) const {
    const int last = std::min(end, static_cast<int>(a.states.size()) - 1);
    for (int t = 1; t <= last; ++t) {
      const AgentState& s0 = a.states[static_cast<size_t>(t - 1)];
      const AgentState& s1 = a.states[static_cast<size_t>(t)];
      if (!s0.valid || !s1.valid) continue;
      const double f = static_cast<double>(t) / fade_end;
      const Rgb seg = mix(pal_.background, col, 0.2 + 0.8 * f);
      c.stroke({at(s0.position()), at(s1.position())}, px(width_px), gd_color(seg), Cap::kRound);
    }
  }

  void draw_overlay_trail(Canvas& c, const Agent& a, int end) const {
    const int last = std::min(end, static_cast<int>(a.states.size()) - 1);
    std::vector<Vec2> run;
    const double w = px(std::clamp(0.25 * ppm_, 1.4, 2.2));
    auto flush = [&] {
      if (run.size() >= 2) c.stroke_dashed(run, w, gd_color(pal_.overlay), px(6.0), px(4.0));
      run.clear();
    };
    for (int t = 0; t <= last; ++t) {
      const AgentState& s = a.states[static_cast<size_t>(t)];
      if (!s.valid) {
        flush();
        continue;
      }
      run.push_back(at(s.position()));
    }
    flush();
  }

  /// The state drawn for `a` at `step`; for stills, the last valid one before it (faded).
  const AgentState* state_for_box(const Agent& a, int step, bool still, bool* faded) const {
    *faded = false;
    if (step >= 0 && step < static_cast<int>(a.states.size()) && a.states[static_cast<size_t>(step)].valid) {
      return &a.states[static_cast<size_t>(step)];
    }
    if (!still) return nullptr;
    for (int t = std::min(step, static_cast<int>(a.states.size()) - 1); t >= 0; --t) {
      if (a.states[static_cast<size_t>(t)].valid) {
        *faded = true;
        return &a.states[static_cast<size_t>(t)];
      }
    }
    return nullptr;
  }

  void draw_box_at(Canvas& c, const Agent& a, int step, bool still, bool is_ego) const {
    bool faded = false;
    const AgentState* s = state_for_box(a, step, still, &faded);
    if (!s) return;
    Rgb fill = is_ego ? pal_.ego : color_of(a);
    Rgb edge = outline_of(fill), tint = tint_of(fill);
    if (faded) {
      fill = mix(fill, pal_.background, 0.55);
      edge = mix(edge, pal_.background, 0.55);
      tint = mix(tint, pal_.background, 0.55);
    }
    draw_agent_shape(c, a, *s, fill, edge, tint);
  }

  /// Body axes of an agent in supersampled pixels: centre, forward and left unit vectors (image
  /// coordinates, y down), half length and half width with minimum sizes applied.
  struct Body {
    Vec2 c, f, l;
    double hl, hw;
    [[nodiscard]] Vec2 p(double along, double across) const { return c + f * along + l * across; }
  };

  [[nodiscard]] Body body_of(const Agent& a, const AgentState& s, double min_l_m, double min_w_m) const {
    Body b;
    b.c = at(s.position());
    const Vec2 tip = at(s.position() + geometry::rotate({1, 0}, s.heading_rad));
    b.f = (tip - b.c) / (tip - b.c).norm();
    b.l = Vec2{b.f.y, -b.f.x};  // left of forward in y-down image coordinates
    b.hl = 0.5 * std::max(m(a.length_m > 0 ? a.length_m : min_l_m), px(4.0));
    b.hw = 0.5 * std::max(m(a.width_m > 0 ? a.width_m : min_w_m), px(2.5));
    return b;
  }

  void draw_agent_shape(Canvas& c, const Agent& a, const AgentState& s, Rgb fill, Rgb edge, Rgb tint) const {
    const double ew = px(1.2);
    switch (a.type) {
      case AgentType::kPedestrian: {
        const double r = std::max(m(0.5 * std::max({a.length_m, a.width_m, 0.8})), px(3.5));
        c.fill_circle(at(s.position()), r, gd_color(edge));
        c.fill_circle(at(s.position()), r - ew, gd_color(fill));
        break;
      }
      case AgentType::kCyclist: {
        Body b = body_of(a, s, 1.8, 0.8);
        b.hl = std::max(b.hl, m(0.9));
        b.hw = std::max(b.hw, m(0.5));
        const std::vector<Vec2> arrow = {b.p(b.hl, 0), b.p(-b.hl, b.hw), b.p(-0.45 * b.hl, 0), b.p(-b.hl, -b.hw)};
        c.fill_polygon(arrow, gd_color(fill));
        c.stroke_closed(arrow, ew, gd_color(edge));
        break;
      }
      default: {
        const Body b = body_of(a, s, 4.5, 2.0);
        const std::vector<Vec2> box = {b.p(b.hl, -b.hw), b.p(b.hl, b.hw), b.p(-b.hl, b.hw), b.p(-b.hl, -b.hw)};
        c.fill_polygon(box, gd_color(fill));
        // Heading chevron in the front part of the box (clear of the centre pixel).
        const std::vector<Vec2> chevron = {b.p(0.84 * b.hl, 0), b.p(0.2 * b.hl, 0.55 * b.hw),
                                           b.p(0.2 * b.hl, -0.55 * b.hw)};
        c.fill_polygon(chevron, gd_color(tint));
        c.stroke_closed(box, ew, gd_color(edge));
        break;
      }
    }
  }

  void draw_overlay_box(Canvas& c, const Agent& a, const AgentState& s) const {
    const int col = gd_color(pal_.overlay);
    const double w = px(1.5);
    if (a.type == AgentType::kPedestrian) {
      const double r = std::max(m(0.5 * std::max({a.length_m, a.width_m, 0.8})), px(3.5));
      std::vector<Vec2> ring;
      for (int k = 0; k < 16; ++k) {
        const double ang = k * geometry::kPi / 8.0;
        ring.push_back(at(s.position()) + Vec2{std::cos(ang), std::sin(ang)} * r);
      }
      c.stroke_closed(ring, w, col);
      return;
    }
    const Body b = body_of(a, s, a.type == AgentType::kCyclist ? 1.8 : 4.5, a.type == AgentType::kCyclist ? 0.8 : 2.0);
    const std::vector<Vec2> box = {b.p(b.hl, -b.hw), b.p(b.hl, b.hw), b.p(-b.hl, b.hw), b.p(-b.hl, -b.hw)};
    c.stroke_closed(box, w, col);
    c.stroke({b.p(0.3 * b.hl, 0), b.p(b.hl, 0)}, w, col, Cap::kButt);  // heading tick
  }

  // ---- annotations (final-size canvas) ----

  void draw_labels(Canvas& c, int step, bool still) const {
    gdFontPtr font = gdFontGetSmall();
    const int halo = gd_color(Rgb{0xFF, 0xFF, 0xFF});
    for (size_t i = 0; i < scene_.agents.size(); ++i) {
      const Agent& a = scene_.agents[i];
      bool faded = false;
      const AgentState* s = state_for_box(a, step, still, &faded);
      if (!s) continue;
      const Vec2 p = vp_.to_pixel(s->position());
      const double r = 0.5 * std::max(a.length_m, a.width_m) * ppm_;
      const std::string text = static_cast<int>(i) == scene_.ego_index ? "ego" : std::to_string(i);
      c.text_halo(font, static_cast<int>(p.x + 0.7 * r + 2), static_cast<int>(p.y - 0.7 * r - font->h), text,
                  gd_color(pal_.text), halo);
    }
  }

  void panel(Canvas& c, int x, int y, int w, int h) const {
    c.fill_rect(x, y, x + w, y + h, gd_color(pal_.panel, 0.82));
    const int border = gd_color(mix(pal_.panel, pal_.text, 0.25));
    gdImageRectangle(c.image(), x, y, x + w - 1, y + h - 1, border);
  }

  /// Top-left panel: "<source>  <scenario id>", then the window, the rate and the agent counts
  /// (wrapped at " | " to fit the image), then the clock for animations (time_s >= 0).
  void draw_caption(Canvas& c, double time_s) const {
    gdFontPtr title = gdFontGetMediumBold(), body = gdFontGetSmall();
    const scene::Provenance& pv = scene_.provenance;
    std::string line1 = pv.source.empty() ? "scene" : pv.source;
    line1 += "  " + (pv.scenario_id.empty() ? std::string("(no scenario id)") : pv.scenario_id);
    const Counts n = count_agents(scene_);
    std::string agents = plural(n.vehicles, "vehicle", "vehicles");
    if (n.pedestrians) agents += ", " + plural(n.pedestrians, "pedestrian", "pedestrians");
    if (n.cyclists) agents += ", " + plural(n.cyclists, "cyclist", "cyclists");
    if (n.others) agents += ", " + plural(n.others, "other", "others");
    const double rate = 1.0 / scene_.dt_s;
    const std::string rate_s =
        std::abs(rate - std::round(rate)) < 1e-6 ? std::to_string(static_cast<int>(std::lround(rate))) : fixed1(rate);
    const std::vector<std::string> parts = {"window start step " + std::to_string(pv.window_start),
                                            fixed1(scene_.num_steps * scene_.dt_s) + " s at " + rate_s + " Hz", agents};
    const int pad = 7;
    const int max_chars = std::max(8, (c.width() - 20 - 2 * pad) / body->w);
    std::vector<std::string> lines;
    for (const std::string& part : parts) {
      if (!lines.empty() && lines.back().size() + 5 + part.size() <= static_cast<size_t>(max_chars)) {
        lines.back() += "  |  " + part;
      } else {
        lines.push_back(part);
      }
    }
    const std::string clock = time_s >= 0.0
                                  ? "t = " + fixed1(time_s) + " s of " + fixed1(scene_.num_steps * scene_.dt_s) + " s"
                                  : std::string();
    int text_w = static_cast<int>(line1.size()) * title->w;
    for (const std::string& l : lines) text_w = std::max(text_w, static_cast<int>(l.size()) * body->w);
    text_w = std::max(text_w, static_cast<int>(clock.size()) * title->w);
    const int w = std::min(text_w + 2 * pad, c.width() - 20);
    const int h =
        title->h + static_cast<int>(lines.size()) * body->h + 2 * pad + 2 + (clock.empty() ? 0 : title->h + 3);
    panel(c, 10, 10, w, h);
    int y = 10 + pad;
    c.text(title, 10 + pad, y, line1, gd_color(pal_.text));
    y += title->h + 2;
    for (const std::string& l : lines) {
      c.text(body, 10 + pad, y, l, gd_color(mix(pal_.text, pal_.panel, 0.25)));
      y += body->h;
    }
    if (!clock.empty()) c.text(title, 10 + pad, y + 3, clock, gd_color(pal_.text));
  }

  void draw_legend(Canvas& c) const {
    gdFontPtr font = gdFontGetSmall();
    const Counts n = count_agents(scene_);
    struct Entry {
      int kind;  // 0 box, 1 dot, 2 arrow, 3 dashed line
      Rgb col;
      std::string label;
    };
    std::vector<Entry> entries = {{0, pal_.ego, "ego"}};
    if (n.vehicles > (scene_.ego().is_vehicle() ? 1 : 0)) entries.push_back({0, pal_.vehicle, "vehicle"});
    if (n.pedestrians) entries.push_back({1, pal_.pedestrian, "pedestrian"});
    if (n.cyclists) entries.push_back({2, pal_.cyclist, "cyclist"});
    if (n.others) entries.push_back({0, pal_.other_agent, "other"});
    if (overlay_) entries.push_back({3, pal_.overlay, o_.overlay_label});
    const int pad = 7, sw = 16, gap = 14;
    int w = pad;
    for (const Entry& e : entries) w += sw + 5 + static_cast<int>(e.label.size()) * font->w + gap;
    w += pad - gap;
    const int h = font->h + 2 * pad;
    const int x0 = 10, y0 = c.height() - 10 - h;
    panel(c, x0, y0, w, h);
    int x = x0 + pad;
    const int cy = y0 + pad + font->h / 2;
    for (const Entry& e : entries) {
      const int fill = gd_color(e.col), edge = gd_color(outline_of(e.col));
      switch (e.kind) {
        case 0:
          gdImageFilledRectangle(c.image(), x, cy - 4, x + sw - 1, cy + 3, fill);
          gdImageRectangle(c.image(), x, cy - 4, x + sw - 1, cy + 3, edge);
          break;
        case 1:
          gdImageFilledEllipse(c.image(), x + sw / 2, cy, 9, 9, fill);
          break;
        case 2: {
          gdPoint tri[3] = {{x + sw - 2, cy}, {x + 2, cy - 5}, {x + 2, cy + 5}};
          gdImageFilledPolygon(c.image(), tri, 3, fill);
          break;
        }
        default:
          for (int k = 0; k < sw; k += 6)
            gdImageFilledRectangle(c.image(), x + k, cy - 1, x + std::min(k + 3, sw - 1), cy, fill);
          break;
      }
      x += sw + 5;
      c.text(font, x, y0 + pad, e.label, gd_color(pal_.text));
      x += static_cast<int>(e.label.size()) * font->w + gap;
    }
  }

  void draw_scale_bar(Canvas& c) const {
    gdFontPtr font = gdFontGetSmall();
    static constexpr double kLengths[] = {1, 2, 5, 10, 20, 25, 50, 100, 200, 500, 1000, 2000, 5000};
    double len = kLengths[0];
    for (double l : kLengths) {
      if (l * ppm_ <= 0.15 * c.width()) len = l;
    }
    const int bar = std::max(1, static_cast<int>(std::lround(len * ppm_)));
    const std::string label = std::to_string(static_cast<int>(len)) + " m";
    const int pad = 7;
    const int w = std::max(bar, static_cast<int>(label.size()) * font->w) + 2 * pad;
    const int h = font->h + 2 * pad + 8;
    const int x0 = c.width() - 10 - w, y0 = c.height() - 10 - h;
    panel(c, x0, y0, w, h);
    const int bx = x0 + (w - bar) / 2, by = y0 + h - pad - 3;
    const int col = gd_color(pal_.text);
    gdImageFilledRectangle(c.image(), bx, by, bx + bar - 1, by + 1, col);
    gdImageFilledRectangle(c.image(), bx, by - 4, bx + 1, by + 1, col);
    gdImageFilledRectangle(c.image(), bx + bar - 2, by - 4, bx + bar - 1, by + 1, col);
    c.text(font, x0 + (w - static_cast<int>(label.size()) * font->w) / 2, y0 + pad - 1, label, col);
  }

  const Scene& scene_;
  const RenderOptions& o_;
  const Palette& pal_;
  const Scene* overlay_;
  Viewport vp_;
  int ss_;
  double ppm_ = 1.0;
  Bounds view_{};
};

namespace detail {

Renderer::Renderer(const Scene& scene, const RenderOptions& options, const Scene* overlay)
    : impl_(std::make_unique<Impl>(scene, options, overlay)) {}
Renderer::~Renderer() = default;
int Renderer::supersample() const { return impl_->supersample(); }
Canvas Renderer::draw_static() const { return impl_->draw_static(); }
void Renderer::draw_dynamic(Canvas& c, int step, int trail_end, bool still) const {
  impl_->draw_dynamic(c, step, trail_end, still);
}
void Renderer::draw_annotations(Canvas& c, int step, bool still, double time_s) const {
  impl_->draw_annotations(c, step, still, time_s);
}
Canvas Renderer::render_still() const { return impl_->render_still(); }
std::vector<Rgb> Renderer::key_colors() const { return impl_->key_colors(); }

}  // namespace detail

}  // namespace itraj::viz
