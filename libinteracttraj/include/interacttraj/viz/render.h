// Pictures of a Scene: a PNG still and an animated GIF that plays the window in real time (libgd).
//
//   itraj::viz::RenderOptions opt;             // 900 x 900 px, view fitted to the agents
//   itraj::viz::render_png(scene, "scene.png", opt);
//   itraj::viz::render_gif(scene, "scene.gif", opt);
//   itraj::viz::render_file(generated, "cmp.png", opt, &real);   // `real` drawn dashed on top
//
// What is drawn (docs/rendering.md has the colours): a road surface under the lanes, crosswalks
// and other areas, road edges, road lines (dashed for broken types, doubled for double types),
// lane centrelines with direction chevrons, stop signs, traffic-signal stop points, then every
// agent: vehicles as oriented filled boxes with a heading chevron (the ego in its own colour),
// pedestrians as dots, cyclists as oriented arrowheads, each with its trail (older positions
// fainter). A caption (source, scenario id, window start, agent counts), a legend and a scale bar
// are drawn with libgd's built-in fonts.
//
//   * Still (PNG): full trajectories over the window, boxes at RenderOptions::box_step (default:
//     the last step).
//   * Animation (GIF): one frame per step (or per gif_step_stride steps), frame delay = dt in
//     GIF's 1/100 s (dt = 0.1 s -> 10), looping forever; boxes move and trails grow.
//
// Frame: the picture is drawn in the scene's own frame (Scene::frame, any kind), x to the right and
// y up, centred on the ego's position at step 0 (its first valid step if it is invalid at 0).
// Antialiasing: geometry is drawn at `supersample` times the size and downsampled by area
// averaging (libgd's own antialiasing only covers 1-px lines); text is drawn after downsampling so
// the built-in bitmap fonts stay crisp.
//
// Errors: a scene that fails scene::validate (no agents, no steps, ...), invalid options or an
// unwritable output path throw itraj::Error naming the path or the field.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"

namespace itraj::viz {

/// An opaque colour, 8 bits per channel.
struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  constexpr bool operator==(Rgb o) const { return r == o.r && g == o.g && b == o.b; }
};

/// Every colour the renderer uses (defaults: docs/rendering.md).
struct Palette {
  Rgb background{0xF4, 0xF4, 0xF1};
  Rgb road_surface{0xC5, 0xCA, 0xD1};  ///< lanes widened to lane_width_m
  Rgb lane_centerline{0xF2, 0xF4, 0xF6};
  Rgb road_line_white{0xFF, 0xFF, 0xFF};
  Rgb road_line_yellow{0xE3, 0xAE, 0x12};
  Rgb road_line_unknown{0xA9, 0xAE, 0xB5};
  Rgb road_edge{0x4A, 0x50, 0x58};
  Rgb crosswalk{0xFF, 0xFF, 0xFF};
  Rgb speed_bump{0xE8, 0xB3, 0x4B};
  Rgb driveway{0xB7, 0xBC, 0xC4};
  Rgb stop_sign{0xC9, 0x2A, 0x2A};
  Rgb signal_stop{0xE0, 0x31, 0x31};
  Rgb signal_caution{0xF2, 0xB7, 0x05};
  Rgb signal_go{0x2F, 0x9E, 0x44};
  Rgb signal_unknown{0x86, 0x8E, 0x96};
  Rgb ego{0xF0, 0x5A, 0x28};      ///< ego box fill and trail
  Rgb vehicle{0x3A, 0x78, 0xC9};  ///< other vehicles
  Rgb pedestrian{0x1B, 0x9E, 0x77};
  Rgb cyclist{0x8E, 0x4F, 0xC2};
  Rgb other_agent{0x86, 0x8E, 0x96};  ///< AgentType kOther / kUnset
  Rgb overlay{0x21, 0x25, 0x29};      ///< the optional second set of trajectories (dashed)
  Rgb text{0x21, 0x25, 0x29};
  Rgb panel{0xFF, 0xFF, 0xFF};  ///< caption / legend background (drawn translucent)
};

struct RenderOptions {
  int width_px = 900;  ///< output image size, in [16, 8192]
  int height_px = 900;
  /// Half of the visible extent along the shorter image side, in metres, centred on the ego at
  /// step 0; 0 = fit: the view is centred on the bounding box of every valid position of the
  /// agents whose first valid position lies within fit_radius_m of the ego's, and shows all of
  /// it (half extent clamped to [20 m, fit_radius_m + 60 m]).
  double view_half_size_m = 0.0;
  double fit_radius_m = 60.0;
  bool show_labels = false;       ///< agent index next to each agent
  bool show_caption = true;       ///< top-left: source, scenario, window start, counts (+ time)
  bool show_legend = true;        ///< bottom-left: agent colours
  bool show_scale_bar = true;     ///< bottom-right: a 5/10/20/50/100 m bar
  bool draw_road_surface = true;  ///< lanes widened to lane_width_m as a grey road surface
  double lane_width_m = 3.8;
  /// Still: the step whose boxes are drawn; -1 = the last step. An agent invalid there is drawn
  /// faded at its last valid step before it, or not at all when it has none.
  int box_step = -1;
  int supersample = 3;                    ///< in [1, 4]; 1 disables antialiasing
  int gif_step_stride = 1;                ///< GIF: a frame every k steps, delay k * dt
  std::string overlay_label = "overlay";  ///< legend text for the dashed second set
  Palette palette;
  /// Throws itraj::Error naming the first bad field.
  void validate() const;
};

/// Where the world lands in the image. Pixel coordinates are continuous, x right, y down; pixel
/// (i, j) covers [i, i + 1) x [j, j + 1), so the view centre maps to (width_px / 2, height_px / 2).
struct Viewport {
  scene::Vec2 center_m;  ///< world point at the image centre (scene frame)
  double pixels_per_m = 1.0;
  int width_px = 0;
  int height_px = 0;
  [[nodiscard]] scene::Vec2 to_pixel(scene::Vec2 world_m) const;
  /// Half extents of the visible world rectangle, metres.
  [[nodiscard]] double half_width_m() const { return 0.5 * width_px / pixels_per_m; }
  [[nodiscard]] double half_height_m() const { return 0.5 * height_px / pixels_per_m; }
};

/// The viewport render_* uses for this scene and these options (validates both).
[[nodiscard]] Viewport make_viewport(const scene::Scene& scene, const RenderOptions& options);

/// In-memory renders: the bytes of a PNG / an animated GIF. `overlay`, when given, is a second
/// set of trajectories in the same frame and time grid (e.g. the real ones beside generated
/// ones): its agents are drawn dashed with outlined boxes in Palette::overlay; its map is ignored.
[[nodiscard]] std::vector<uint8_t> render_png_bytes(const scene::Scene& scene, const RenderOptions& options = {},
                                                    const scene::Scene* overlay = nullptr);
[[nodiscard]] std::vector<uint8_t> render_gif_bytes(const scene::Scene& scene, const RenderOptions& options = {},
                                                    const scene::Scene* overlay = nullptr);

/// Renders to a file. Throws itraj::Error naming `path` when it cannot be written.
void render_png(const scene::Scene& scene, const std::string& path, const RenderOptions& options = {},
                const scene::Scene* overlay = nullptr);
void render_gif(const scene::Scene& scene, const std::string& path, const RenderOptions& options = {},
                const scene::Scene* overlay = nullptr);

enum class ImageFormat : int8_t { kPng = 0, kGif = 1 };
/// The format for a path's extension (.png / .gif, any case); throws itraj::Error otherwise.
[[nodiscard]] ImageFormat format_for_path(const std::string& path);
/// render_png or render_gif, chosen by format_for_path(path).
void render_file(const scene::Scene& scene, const std::string& path, const RenderOptions& options = {},
                 const scene::Scene* overlay = nullptr);

}  // namespace itraj::viz
