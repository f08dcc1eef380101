#include "interacttraj/viz/plot.h"

#include <gd.h>
#include <gdfontmb.h>
#include <gdfonts.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "viz/canvas.h"

namespace itraj::viz {

using detail::Canvas;
using detail::Cap;
using detail::gd_color;
using geometry::Vec2;

namespace {

// ---- look ---------------------------------------------------------------------------------------

constexpr Rgb kBackground{0xFF, 0xFF, 0xFF};
constexpr Rgb kFrame{0x44, 0x44, 0x44};
constexpr Rgb kGrid{0xE0, 0xE0, 0xE0};
constexpr Rgb kMinorGrid{0xF2, 0xF2, 0xF2};
constexpr Rgb kText{0x21, 0x25, 0x29};
constexpr Rgb kNote{0x86, 0x8E, 0x96};
constexpr Rgb kLegendEdge{0xC8, 0xC8, 0xC8};

constexpr Rgb kPalette[] = {
    {0x1F, 0x77, 0xB4}, {0xFF, 0x7F, 0x0E}, {0x2C, 0xA0, 0x2C}, {0xD6, 0x27, 0x28}, {0x94, 0x67, 0xBD},
    {0x8C, 0x56, 0x4B}, {0xE3, 0x77, 0xC2}, {0x7F, 0x7F, 0x7F}, {0xBC, 0xBD, 0x22}, {0x17, 0xBE, 0xCF},
};
constexpr size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

constexpr double kLineWidthPx = 2.0;
constexpr double kDotRadiusPx = 3.0;
constexpr int kTickLenPx = 4;

Rgb hsv(double h, double s, double v) {
  h = (h - std::floor(h)) * 6.0;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 1:
      r = q;
      g = v;
      b = p;
      break;
    case 2:
      r = p;
      g = v;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = v;
      break;
    case 4:
      r = t;
      g = p;
      b = v;
      break;
    case 5:
      r = v;
      g = p;
      b = q;
      break;
    default:
      break;
  }
  auto ch = [](double x) { return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255)); };
  return {ch(r), ch(g), ch(b)};
}

Rgb series_color(size_t i) {
  if (i < kPaletteSize) return kPalette[i];
  if (i < 2 * kPaletteSize) return detail::mix(kPalette[i - kPaletteSize], Rgb{0, 0, 0}, 0.45);
  return hsv(0.05 + 0.6180339887 * static_cast<double>(i - 2 * kPaletteSize), 0.85, 0.5);
}

int text_width(gdFontPtr f, const std::string& s) { return static_cast<int>(s.size()) * f->w; }

/// `s` cut to at most `max_px` wide, with "..." where it was cut.
std::string fit_text(gdFontPtr f, const std::string& s, int max_px) {
  const int max_chars = std::max(0, max_px / f->w);
  if (static_cast<int>(s.size()) <= max_chars) return s;
  if (max_chars <= 3) return s.substr(0, static_cast<size_t>(max_chars));
  return s.substr(0, static_cast<size_t>(max_chars - 3)) + "...";
}

// ---- ticks --------------------------------------------------------------------------------------

struct Tick {
  double v;           ///< axis coordinate (log10 of the value on a log axis)
  std::string label;  ///< may be empty: a grid line and a short tick only
  bool major = true;  ///< grid colour: kGrid, else the lighter kMinorGrid
};

/// "%.{digits}g" without the "+" and leading zeros of the exponent: 1e+06 -> 1e6, 2.5e-05 -> 2.5e-5.
std::string tidy_g(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  std::string s(buf);
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  bool neg = false;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    neg = ex[0] == '-';
    ex.erase(0, 1);
  }
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + ex;
}

/// A label for a linear tick at k * step.
std::string linear_label(double v, double step, double max_abs) {
  if (std::abs(v) < 1e-9 * step) v = 0.0;  // no "-0"
  if (max_abs >= 1e7 || step < 1e-4) return tidy_g(v, 6);
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

/// A label for m x 10^k on a log axis: plain from 0.1 to 1000, "me k" outside.
std::string log_label(int m, int k) {
  if (k >= -1 && k <= 3) return tidy_g(m * std::pow(10.0, k), 6);
  return std::to_string(m) + "e" + std::to_string(k);
}

/// The nice step (1, 2 or 5 x 10^k) at or above `raw`, then `bump` sizes further up (down when
/// negative).
double nice_step(double raw, int bump) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  static constexpr double kMant[] = {1, 2, 5};
  const double f = raw / mag;
  int idx = f <= 1.0 + 1e-9 ? 0 : f <= 2.0 + 1e-9 ? 1 : f <= 5.0 + 1e-9 ? 2 : 3;
  idx += bump;
  const int mant = ((idx % 3) + 3) % 3, exp10 = (idx - mant) / 3;
  return kMant[mant] * mag * std::pow(10.0, exp10);
}

/// Round ticks in [lo, hi] at most about one per `min_gap_px`, labels that fit between them
/// (`horizontal`: labels side by side, so their widths matter).
std::vector<Tick> linear_ticks(double lo, double hi, double length_px, double min_gap_px, gdFontPtr font,
                               bool horizontal) {
  const double span = hi - lo;
  const double target = std::max(1.0, length_px / min_gap_px);
  const double max_abs = std::max(std::abs(lo), std::abs(hi));
  int widest = 0;
  auto make = [&](int bump) {
    const double step = nice_step(span / target, bump);
    std::vector<Tick> ticks;
    widest = 0;
    const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
    for (double k = k0; k <= k1; k += 1.0) {
      Tick t{k * step, linear_label(k * step, step, max_abs), true};
      widest = std::max(widest, text_width(font, t.label));
      ticks.push_back(std::move(t));
    }
    return ticks;
  };
  // Smaller steps until at least two ticks show, then larger ones until the labels keep apart.
  int bump = 0;
  std::vector<Tick> ticks = make(bump);
  while (ticks.size() < 2 && bump > -6) ticks = make(--bump);
  while (ticks.size() > 2 && bump < 12) {
    const double gap_px = nice_step(span / target, bump) / span * length_px;
    const double need = horizontal ? widest + 14.0 : font->h + 6.0;
    if (gap_px >= need) break;
    std::vector<Tick> next = make(++bump);
    if (next.size() < 2) break;
    ticks = std::move(next);
  }
  return ticks;
}

/// Ticks for a log10 axis over [lo, hi] (log10 units). Two or more decades in range: the decades
/// (every `stride`-th labelled when they are close), a minor grid at 2..9 x 10^k where there is
/// room, and labels at 2 and 5 x 10^k as well when fewer than four decades show. Fewer: labels at
/// 1, 2, 5 x 10^k, then at the other mantissas where they fit; a range holding fewer than two of
/// those gets round linear values.
std::vector<Tick> log_ticks(double lo, double hi, double length_px, gdFontPtr font) {
  const double ppd = length_px / (hi - lo);  // pixels per decade
  const int k0 = static_cast<int>(std::ceil(lo - 1e-9)), k1 = static_cast<int>(std::floor(hi + 1e-9));
  const double need = font->h + 6.0;  // pixels between two labels
  std::vector<Tick> ticks;
  std::vector<double> labelled;
  auto in_range = [&](double v) { return v >= lo - 1e-9 && v <= hi + 1e-9; };
  auto fits = [&](double v) {
    for (double u : labelled) {
      if (std::abs(u - v) * ppd < need) return false;
    }
    return true;
  };
  auto mantissa_tick = [&](int m, int k, bool try_label, bool major) {
    const double v = k + std::log10(static_cast<double>(m));
    if (!in_range(v)) return;
    Tick t{v, "", false};
    if (try_label && fits(v)) {
      t.label = log_label(m, k);
      t.major = major;
      labelled.push_back(v);
    }
    ticks.push_back(std::move(t));
  };
  const int decades = k1 - k0 + 1;
  if (decades >= 2) {
    int stride = 1;
    for (int s : {1, 2, 3, 5, 10, 20, 50, 100}) {
      stride = s;
      if (s * ppd >= need + 2.0) break;
    }
    for (int k = k0; k <= k1; ++k) {
      if (((k % stride) + stride) % stride != 0) continue;
      ticks.push_back({static_cast<double>(k), log_label(1, k), true});
      labelled.push_back(k);
    }
    if (stride == 1) {
      const bool label_2_5 = decades < 4;
      for (int k = k0 - 1; k <= k1; ++k) {
        for (int m = 2; m <= 9; ++m) {
          const bool labelled_m = label_2_5 && (m == 2 || m == 5);
          if (ppd >= 80.0 || labelled_m) mantissa_tick(m, k, labelled_m, false);
        }
      }
    }
    return ticks;
  }
  for (int m : {1, 2, 5}) {
    for (int k = k0 - 1; k <= k1; ++k) mantissa_tick(m, k, true, true);
  }
  const bool more_labels = labelled.size() < 4;
  for (int m : {3, 4, 6, 7, 8, 9}) {
    for (int k = k0 - 1; k <= k1; ++k) mantissa_tick(m, k, more_labels, false);
  }
  if (labelled.size() >= 2) return ticks;
  // A range too narrow for any of those: round values in linear units, placed on the log axis.
  const double vlo = std::pow(10.0, lo), vhi = std::pow(10.0, hi);
  std::vector<Tick> lin = linear_ticks(vlo, vhi, length_px, 50.0, font, false);
  for (Tick& t : lin) t.v = std::log10(t.v);
  lin.erase(std::remove_if(lin.begin(), lin.end(), [](const Tick& t) { return !std::isfinite(t.v); }), lin.end());
  return lin;
}

// ---- data ---------------------------------------------------------------------------------------

/// A series' drawable points, in axis coordinates, split at skipped points.
struct Runs {
  std::vector<std::vector<Vec2>> runs;
  size_t points = 0;
};

Runs drawable_runs(const Series& s, bool log_y) {
  Runs r;
  std::vector<Vec2> run;
  for (size_t i = 0; i < s.x.size(); ++i) {
    const double x = s.x[i], y = s.y[i];
    const bool ok = std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
    if (!ok) {
      if (!run.empty()) r.runs.push_back(std::move(run));
      run.clear();
      continue;
    }
    run.push_back({x, log_y ? std::log10(y) : y});
    ++r.points;
  }
  if (!run.empty()) r.runs.push_back(std::move(run));
  return r;
}

/// Dense polylines thinned to at most four points per pixel column: of each run of consecutive
/// points in one column, the first, the lowest, the highest and the last, in their order. What is
/// drawn stays the same up to a pixel; a million-point curve then draws in milliseconds.
std::vector<Vec2> decimate(const std::vector<Vec2>& pts) {
  if (pts.size() < 8) return pts;
  std::vector<Vec2> out;
  out.reserve(std::min<size_t>(pts.size(), 16384));
  size_t i = 0;
  while (i < pts.size()) {
    const double col = std::floor(pts[i].x);
    size_t j = i, lo = i, hi = i;
    while (j + 1 < pts.size() && std::floor(pts[j + 1].x) == col) {
      ++j;
      if (pts[j].y < pts[lo].y) lo = j;
      if (pts[j].y > pts[hi].y) hi = j;
    }
    size_t keep[4] = {i, std::min(lo, hi), std::max(lo, hi), j};
    for (size_t k = 0; k < 4; ++k) {
      if (k == 0 || keep[k] != keep[k - 1]) out.push_back(pts[keep[k]]);
    }
    i = j + 1;
  }
  return out;
}

struct Range {
  double lo, hi;
};

/// The extent padded by `frac` of its span; a single value widened by rel x |value| on each side
/// (by `single` when that is 0).
Range padded(double lo, double hi, double frac, double single, double rel) {
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double half = rel * std::abs(lo) > 0.0 ? rel * std::abs(lo) : single;
    return {lo - half, hi + half};
  }
  const double pad = frac * (hi - lo);
  return {lo - pad, hi + pad};
}

void check_options(const PlotOptions& o) {
  ITRAJ_CHECK(o.width_px >= 200 && o.width_px <= 8192, "PlotOptions.width_px must be in [200, 8192], found %d",
              o.width_px);
  ITRAJ_CHECK(o.height_px >= 200 && o.height_px <= 8192, "PlotOptions.height_px must be in [200, 8192], found %d",
              o.height_px);
}

std::string series_label(const Series& s, size_t i) {
  return s.name.empty() ? "series " + std::to_string(i + 1) : s.name;
}

// ---- the chart ----------------------------------------------------------------------------------

class Chart {
 public:
  Chart(const std::vector<Series>& series, const PlotOptions& o) : series_(series), o_(o) {
    check_options(o);
    for (size_t i = 0; i < series.size(); ++i) {
      const Series& s = series[i];
      ITRAJ_CHECK(s.x.size() == s.y.size(), "viz: plot series '%s' (index %zu): x has %zu points but y has %zu",
                  s.name.c_str(), i, s.x.size(), s.y.size());
      runs_.push_back(drawable_runs(s, o.log_y));
      any_points_ = any_points_ || runs_.back().points > 0;
      any_values_ = any_values_ || !s.x.empty();
      any_named_ = any_named_ || !s.name.empty();
    }
    fit_ranges();
    layout();
  }

  [[nodiscard]] Canvas draw() const {
    const int w = o_.width_px, h = o_.height_px;
    const double pixels = static_cast<double>(w) * h;
    const int ss = pixels * 9 <= 40e6 ? 3 : pixels * 4 <= 64e6 ? 2 : 1;
    Canvas hi(w * ss, h * ss);
    hi.clear(kBackground);
    draw_grid(hi, ss);
    draw_series(hi, ss);
    Canvas c = ss > 1 ? hi.downsample(ss) : std::move(hi);
    draw_frame_and_ticks(c);
    draw_texts(c);
    if (!any_points_) draw_no_data(c);
    if (any_named_) draw_legend(c);
    return c;
  }

 private:
  void fit_ranges() {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const Runs& r : runs_) {
      for (const auto& run : r.runs) {
        for (const Vec2& p : run) {
          x0 = std::min(x0, p.x);
          x1 = std::max(x1, p.x);
          y0 = std::min(y0, p.y);
          y1 = std::max(y1, p.y);
        }
      }
    }
    if (!any_points_) {
      x_ = {0.0, 1.0};
      y_ = o_.log_y ? Range{-1.0, 1.0} : Range{0.0, 1.0};
      return;
    }
    ITRAJ_CHECK(std::isfinite(x1 - x0) && std::isfinite(y1 - y0),
                "viz: plot values span too wide a range to draw (x %g .. %g, y %g .. %g)", x0, x1,
                o_.log_y ? std::pow(10.0, y0) : y0, o_.log_y ? std::pow(10.0, y1) : y1);
    x_ = padded(x0, x1, 0.02, 0.5, 0.05);
    y_ = o_.log_y ? padded(y0, y1, 0.05, 0.5, 0.0) : padded(y0, y1, 0.05, 0.5, 0.1);
  }

  void layout() {
    gdFontPtr small = gdFontGetSmall(), title = gdFontGetMediumBold();
    const int w = o_.width_px, h = o_.height_px;
    const int pad = 10;
    top_ = pad + (o_.title.empty() ? 6 : title->h + 10);
    bottom_ = h - (pad + (o_.x_label.empty() ? 0 : small->h + 6) + small->h + kTickLenPx + 4);
    y_ticks_ = o_.log_y ? log_ticks(y_.lo, y_.hi, bottom_ - top_, small)
                        : linear_ticks(y_.lo, y_.hi, bottom_ - top_, 50.0, small, false);
    int widest = 0;
    for (const Tick& t : y_ticks_) widest = std::max(widest, text_width(small, t.label));
    left_ = pad + (o_.y_label.empty() ? 0 : small->h + 8) + widest + kTickLenPx + 4;
    right_ = w - 24;
    x_ticks_ = linear_ticks(x_.lo, x_.hi, right_ - left_, 90.0, small, true);
    ITRAJ_ASSERT(right_ - left_ > 20 && bottom_ - top_ > 20);
  }

  // Continuous pixel coordinates (x right, y down) of axis coordinates; the frame's pixel columns
  // left_ / right_ and rows top_ / bottom_ have their centres at the range ends.
  [[nodiscard]] double px_x(double x) const { return left_ + 0.5 + (x - x_.lo) / (x_.hi - x_.lo) * (right_ - left_); }
  [[nodiscard]] double px_y(double y) const { return bottom_ + 0.5 - (y - y_.lo) / (y_.hi - y_.lo) * (bottom_ - top_); }
  [[nodiscard]] int col_of(double x) const { return static_cast<int>(std::floor(px_x(x))); }
  [[nodiscard]] int row_of(double y) const { return static_cast<int>(std::floor(px_y(y))); }

  void draw_grid(Canvas& c, int ss) const {
    // One whole output pixel per grid line (exact rectangles of the supersampled image), so the
    // lines stay crisp after downsampling.
    auto vline = [&](int col, Rgb colr) {
      if (col <= left_ || col >= right_) return;
      c.fill_rect(col * ss, top_ * ss, (col + 1) * ss, (bottom_ + 1) * ss, gd_color(colr));
    };
    auto hline = [&](int row, Rgb colr) {
      if (row <= top_ || row >= bottom_) return;
      c.fill_rect(left_ * ss, row * ss, (right_ + 1) * ss, (row + 1) * ss, gd_color(colr));
    };
    for (const Tick& t : y_ticks_) {
      if (!t.major) hline(row_of(t.v), kMinorGrid);
    }
    for (const Tick& t : y_ticks_) {
      if (t.major) hline(row_of(t.v), kGrid);
    }
    for (const Tick& t : x_ticks_) vline(col_of(t.v), kGrid);
  }

  void draw_series(Canvas& c, int ss) const {
    gdImageSetClip(c.image(), (left_ + 1) * ss, (top_ + 1) * ss, right_ * ss - 1, bottom_ * ss - 1);
    for (size_t i = 0; i < runs_.size(); ++i) {
      const int col = gd_color(series_color(i));
      for (const auto& run : runs_[i].runs) {
        std::vector<Vec2> pts;
        pts.reserve(run.size());
        for (const Vec2& p : run) pts.push_back(Vec2{px_x(p.x), px_y(p.y)} * static_cast<double>(ss));
        if (pts.size() == 1) {
          c.fill_circle(pts[0], kDotRadiusPx * ss, col);
          continue;
        }
        const std::vector<Vec2> simple = detail::simplify(decimate(pts), 0.15 * ss);
        if (simple.size() == 1) {  // every point on the same pixel
          c.fill_circle(simple[0], kDotRadiusPx * ss, col);
        } else {
          c.stroke(simple, kLineWidthPx * ss, col, Cap::kRound);
        }
      }
    }
    gdImageSetClip(c.image(), 0, 0, c.width() - 1, c.height() - 1);
  }

  void draw_frame_and_ticks(Canvas& c) const {
    gdImagePtr im = c.image();
    const int frame = gd_color(kFrame);
    gdImageRectangle(im, left_, top_, right_, bottom_, frame);
    for (const Tick& t : x_ticks_) {
      const int col = col_of(t.v);
      if (col >= left_ && col <= right_) gdImageLine(im, col, bottom_ + 1, col, bottom_ + kTickLenPx, frame);
    }
    for (const Tick& t : y_ticks_) {
      const int row = row_of(t.v);
      if (row < top_ || row > bottom_) continue;
      const int len = t.label.empty() ? kTickLenPx / 2 : kTickLenPx;
      gdImageLine(im, left_ - len, row, left_ - 1, row, frame);
    }
  }

  void draw_texts(Canvas& c) const {
    gdFontPtr small = gdFontGetSmall(), title = gdFontGetMediumBold();
    const int text = gd_color(kText);
    for (const Tick& t : x_ticks_) {
      const int col = col_of(t.v);
      if (t.label.empty() || col < left_ || col > right_) continue;
      c.text(small, col - text_width(small, t.label) / 2 + 1, bottom_ + kTickLenPx + 3, t.label, text);
    }
    for (const Tick& t : y_ticks_) {
      const int row = row_of(t.v);
      if (t.label.empty() || row < top_ || row > bottom_) continue;
      c.text(small, left_ - kTickLenPx - 4 - text_width(small, t.label), row - small->h / 2, t.label, text);
    }
    if (!o_.title.empty()) {
      const std::string s = fit_text(title, o_.title, o_.width_px - 8);
      c.text(title, (o_.width_px - text_width(title, s)) / 2, 10, s, text);
    }
    if (!o_.x_label.empty()) {
      const std::string s = fit_text(small, o_.x_label, o_.width_px - 8);
      const int x =
          std::clamp((left_ + right_) / 2 - text_width(small, s) / 2, 4, o_.width_px - 4 - text_width(small, s));
      c.text(small, x, o_.height_px - 10 - small->h, s, text);
    }
    if (!o_.y_label.empty()) {
      // gdImageStringUp runs the text upwards from (x, y), glyph tops to the left.
      const std::string s = fit_text(small, o_.y_label, o_.height_px - 8);
      std::vector<unsigned char> buf(s.begin(), s.end());
      buf.push_back(0);
      const int y =
          std::clamp((top_ + bottom_) / 2 + text_width(small, s) / 2, 4 + text_width(small, s), o_.height_px - 4);
      gdImageStringUp(c.image(), small, 10, y, buf.data(), text);
    }
  }

  void draw_no_data(Canvas& c) const {
    gdFontPtr font = gdFontGetMediumBold();
    std::string note = "no data";
    if (o_.log_y && any_values_) note += " (log y axis: values <= 0 skipped)";
    const int x = (left_ + right_) / 2 - text_width(font, note) / 2;
    const int y = (top_ + bottom_) / 2 - font->h / 2;
    c.text(font, x, y, note, gd_color(kNote));
  }

  /// Samples of every drawn line, 2 px apart, in output pixels: to find the legend's corner.
  [[nodiscard]] std::vector<Vec2> line_samples() const {
    std::vector<Vec2> out;
    for (const Runs& r : runs_) {
      for (const auto& run : r.runs) {
        Vec2 prev{px_x(run[0].x), px_y(run[0].y)};
        out.push_back(prev);
        for (size_t k = 1; k < run.size(); ++k) {
          const Vec2 p{px_x(run[k].x), px_y(run[k].y)};
          const double len = (p - prev).norm();
          const int n = std::min(1000, static_cast<int>(std::ceil(len / 2.0)));
          for (int j = 1; j <= n; ++j) out.push_back(prev + (p - prev) * (static_cast<double>(j) / n));
          prev = p;
        }
      }
    }
    return out;
  }

  void draw_legend(Canvas& c) const {
    gdFontPtr font = gdFontGetSmall();
    std::vector<std::string> labels;
    int widest = 0;
    for (size_t i = 0; i < series_.size(); ++i) {
      std::string l = series_label(series_[i], i);
      if (runs_[i].points == 0) l += " (no data)";
      widest = std::max(widest, text_width(font, l));
      labels.push_back(std::move(l));
    }
    const int pad = 7, swatch = 22, gap = 6, row_h = font->h + 3, margin = 8;
    const int bw = pad + swatch + gap + widest + pad;
    const int bh = pad + static_cast<int>(labels.size()) * row_h - 3 + pad;
    // Corners in order of preference; the one over the fewest line samples wins.
    const int xl = left_ + margin, xr = right_ - margin - bw;
    const int yt = top_ + margin, yb = bottom_ - margin - bh;
    const int corners[4][2] = {{xr, yt}, {xl, yt}, {xr, yb}, {xl, yb}};
    const std::vector<Vec2> samples = line_samples();
    int best = 0;
    size_t best_n = std::numeric_limits<size_t>::max();
    for (int k = 0; k < 4; ++k) {
      const double x0 = corners[k][0] - 3, y0 = corners[k][1] - 3;
      const double x1 = x0 + bw + 6, y1 = y0 + bh + 6;
      size_t n = 0;
      for (const Vec2& p : samples) n += (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) ? 1 : 0;
      if (n < best_n) {
        best_n = n;
        best = k;
      }
    }
    const int x0 = corners[best][0], y0 = corners[best][1];
    c.fill_rect(x0, y0, x0 + bw, y0 + bh, gd_color(kBackground, 0.9));
    gdImageRectangle(c.image(), x0, y0, x0 + bw - 1, y0 + bh - 1, gd_color(kLegendEdge));
    for (size_t i = 0; i < labels.size(); ++i) {
      const int ty = y0 + pad + static_cast<int>(i) * row_h;
      const int cy = ty + font->h / 2;
      gdImageFilledRectangle(c.image(), x0 + pad, cy - 1, x0 + pad + swatch - 1, cy, gd_color(series_color(i)));
      c.text(font, x0 + pad + swatch + gap, ty, labels[i], gd_color(kText));
    }
  }

  const std::vector<Series>& series_;
  const PlotOptions& o_;
  std::vector<Runs> runs_;
  bool any_points_ = false, any_values_ = false, any_named_ = false;
  Range x_{0, 1}, y_{0, 1};
  int left_ = 0, right_ = 0, top_ = 0, bottom_ = 0;
  std::vector<Tick> x_ticks_, y_ticks_;
};

struct GdFree {
  void operator()(void* p) const { gdFree(p); }
};

}  // namespace

std::vector<uint8_t> plot_png_bytes(const std::vector<Series>& series, const PlotOptions& options) {
  const Canvas c = Chart(series, options).draw();
  int size = 0;
  std::unique_ptr<void, GdFree> data(gdImagePngPtrEx(c.image(), &size, 6));
  ITRAJ_CHECK(data != nullptr && size > 0, "viz: libgd failed to encode the plot PNG");
  const auto* b = static_cast<const uint8_t*>(data.get());
  return std::vector<uint8_t>(b, b + size);
}

void plot_png(const std::vector<Series>& series, const std::string& path, const PlotOptions& options) {
  ITRAJ_CHECK(!path.empty(), "viz: plot output path is empty");
  const std::vector<uint8_t> bytes = plot_png_bytes(series, options);
  const std::string partial = path + ".partial";
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  ITRAJ_CHECK(f != nullptr, "viz: cannot write plot '%s' (via '%s'): %s", path.c_str(), partial.c_str(),
              std::strerror(errno));
  const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const int write_err = n == bytes.size() ? 0 : errno;
  const int close_rc = std::fclose(f);
  const int close_err = close_rc == 0 ? 0 : errno;
  if (n != bytes.size() || close_rc != 0) {
    std::remove(partial.c_str());
    ITRAJ_FAIL("viz: writing plot '%s' failed: %s", path.c_str(), std::strerror(write_err ? write_err : close_err));
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(partial.c_str());
    ITRAJ_FAIL("viz: cannot move '%s' onto plot '%s': %s", partial.c_str(), path.c_str(), std::strerror(err));
  }
}

}  // namespace itraj::viz
