// The renderer behind render.h (internal to viz): draws one scene, and an optional overlay in
// the same frame, onto supersampled canvases. render.cc draws; encode.cc turns the canvases into
// PNG and GIF bytes.
#pragma once

#include <memory>
#include <vector>

#include "interacttraj/scene/scene.h"
#include "interacttraj/viz/render.h"
#include "viz/canvas.h"

namespace itraj::viz::detail {

class Renderer {
 public:
  /// Validates the overlay (same frame as the scene); both must outlive the renderer.
  Renderer(const scene::Scene& scene, const RenderOptions& options, const scene::Scene* overlay);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The supersampling factor of the canvases drawn on.
  [[nodiscard]] int supersample() const;
  /// Background and map (everything that does not change over the window), supersampled.
  [[nodiscard]] Canvas draw_static() const;
  /// Signals at `step`, trails over [0, trail_end] and boxes at `step` (supersampled canvas).
  /// still: boxes of agents invalid at `step` are drawn faded at their last valid step.
  void draw_dynamic(Canvas& c, int step, int trail_end, bool still) const;
  /// Labels, caption, legend and scale bar on the final-size canvas (time_s < 0: no clock).
  void draw_annotations(Canvas& c, int step, bool still, double time_s) const;
  /// The still: static + dynamic at the box step, downsampled, annotated.
  [[nodiscard]] Canvas render_still() const;
  /// Every colour drawn exactly (not only as an antialiased mix), for the GIF palette.
  [[nodiscard]] std::vector<Rgb> key_colors() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace itraj::viz::detail
