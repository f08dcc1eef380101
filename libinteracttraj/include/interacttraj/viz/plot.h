// Line charts of training curves (loss against step), drawn with libgd: no torch, no Python.
//
//   itraj::viz::Series train{"train", steps, train_loss}, val{"val", val_steps, val_loss};
//   itraj::viz::PlotOptions opt;                 // 960 x 560 px, log y axis
//   opt.title = "run 17";
//   itraj::viz::plot_png({train, val}, "out/loss.png", opt);
//
// What is drawn: a white background, the plot area framed with a light grid at the major ticks
// (lighter still at 2..9 x 10^k on a log axis with room for them), x ticks at round values
// (1, 2, 5 x 10^k apart), y ticks at round values on a linear axis and at decades on a log one
// (labels 1e-3, 1e-2, 0.1, 1, 10, 100, 1000, 1e4: plain numbers from 0.1 to 1000,
// mantissa-e-exponent outside; also labelled at 2 and 5 x 10^k when fewer than four decades
// show, and at 1, 2, 5 then the other mantissas when fewer than two do); one line per series,
// 2 px wide, antialiased; the title centred on top, the axis labels below / left of the axes; a
// legend box listing the series names in the plot area's emptiest corner.
//
//   * Colours: series i gets the i-th of #1F77B4 (blue), #FF7F0E (orange), #2CA02C (green),
//     #D62728 (red), #9467BD (purple), #8C564B (brown), #E377C2 (pink), #7F7F7F (grey),
//     #BCBD22 (olive), #17BECF (cyan); the next ten are those darkened, then dark hues spaced
//     by the golden angle.
//   * Text: built-in libgd fonts; a title or label too wide for the image is cut with "...".
//   * Points: a point whose x or y is not finite, or whose y is <= 0 on a log axis, is skipped and
//     breaks the line there; a point with no drawable neighbour is drawn as a dot.
//   * Ranges: the drawable points' extent with a small margin (x 2 %, y 5 %; a log axis pads in
//     decades); a single value (one point, constant y) is widened around it.
//   * Legend: drawn when at least one series has a name; an unnamed series is listed as
//     "series <i>" (1-based), one with nothing drawable as "<name> (no data)".
//   * No drawable point at all (no series, only empty series, ...): the axes over a default range
//     and a "no data" note.
//
// Errors (itraj::Error): a series whose x and y lengths differ (naming the series and its index),
// width_px / height_px outside [200, 8192], an output path that cannot be written (naming it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace itraj::viz {

/// One curve: y against x, point by point.
struct Series {
  std::string name;
  std::vector<double> x, y;  ///< same length; non-finite points are skipped
};

struct PlotOptions {
  std::string title;             ///< empty: no title line
  std::string x_label = "step";  ///< empty: no label
  std::string y_label = "loss";  ///< drawn rotated, left of the y axis
  bool log_y = true;             ///< log10 y axis (y <= 0 skipped)
  int width_px = 960;            ///< image size, each in [200, 8192]
  int height_px = 560;
};

/// The chart as PNG bytes.
[[nodiscard]] std::vector<uint8_t> plot_png_bytes(const std::vector<Series>& series, const PlotOptions& options);

/// The chart written to `path` atomically: into "<path>.partial", then renamed over `path`, so a
/// reader never sees a half-written file. Throws itraj::Error naming `path` when it cannot be
/// written (the partial file is removed).
void plot_png(const std::vector<Series>& series, const std::string& path, const PlotOptions& options);

}  // namespace itraj::viz
