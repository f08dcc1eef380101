// The loss-curve plotter, checked on the decoded pixels of its PNG bytes.
//
// Series 0 is drawn in #1F77B4 and series 1 in #FF7F0E (plot.h). The lines are 2 px wide and
// antialiased, so their middle pixels keep the exact series colour; tests that locate a line by
// its colour use unnamed series, which draw no legend (whose swatches share the colour).
#include <gd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/core/error.h"
#include "interacttraj/viz/plot.h"
#include "interacttraj/viz/render.h"
#include "decoded_image.h"
#include "test_util/paths.h"

namespace itraj::viz {
namespace {

constexpr Rgb kBlue{0x1F, 0x77, 0xB4};
constexpr Rgb kOrange{0xFF, 0x7F, 0x0E};

using test::decode_png;
using test::Image;
using test::pixel;

bool near(Rgb a, Rgb b, int tol = 3) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

/// Per image column, the rows whose pixel has colour `c`.
std::vector<std::vector<int>> rows_by_column(const Image& im, Rgb c) {
  std::vector<std::vector<int>> out(static_cast<size_t>(gdImageSX(im.get())));
  for (int x = 0; x < gdImageSX(im.get()); ++x) {
    for (int y = 0; y < gdImageSY(im.get()); ++y) {
      if (near(pixel(im, x, y), c)) out[static_cast<size_t>(x)].push_back(y);
    }
  }
  return out;
}

size_t count_color(const Image& im, Rgb c) {
  size_t n = 0;
  for (const auto& col : rows_by_column(im, c)) n += col.size();
  return n;
}

double mean(const std::vector<int>& v) {
  double s = 0;
  for (int x : v) s += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / static_cast<double>(v.size());
}

uint32_t be32(const std::vector<uint8_t>& b, size_t at) {
  return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) | uint32_t{b[at + 3]};
}

Series decay(const std::string& name, int n, double y0, double rate) {
  Series s{name, {}, {}};
  for (int i = 0; i < n; ++i) {
    s.x.push_back(10.0 * i);
    s.y.push_back(y0 * std::exp(-rate * i));
  }
  return s;
}

std::string error_of(const std::vector<Series>& series, const PlotOptions& o) {
  try {
    (void)plot_png_bytes(series, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(Plot, PngSignatureAndSizeFromTheHeader) {
  PlotOptions o;
  o.width_px = 640;
  o.height_px = 360;
  const std::vector<uint8_t> png = plot_png_bytes({decay("train", 50, 3.0, 0.05)}, o);
  ASSERT_GT(png.size(), 33u);
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_TRUE(std::equal(sig, sig + 8, png.begin()));
  EXPECT_EQ(std::string(png.begin() + 12, png.begin() + 16), "IHDR");
  EXPECT_EQ(be32(png, 16), 640u);
  EXPECT_EQ(be32(png, 20), 360u);
  const Image im = decode_png(png);
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(gdImageSX(im.get()), 640);
  EXPECT_EQ(gdImageSY(im.get()), 360);
  EXPECT_TRUE(near(pixel(im, 2, 2), Rgb{0xFF, 0xFF, 0xFF}, 0));  // white background
  // Defaults: 960 x 560.
  const Image def = decode_png(plot_png_bytes({decay("", 5, 1.0, 0.1)}, PlotOptions{}));
  ASSERT_NE(def, nullptr);
  EXPECT_EQ(gdImageSX(def.get()), 960);
  EXPECT_EQ(gdImageSY(def.get()), 560);
}

TEST(Plot, TheSeriesColourRunsAlongTheLine) {
  PlotOptions o;
  o.log_y = false;
  Series s{"", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(0.5 + 0.01 * i);  // a straight rising line
  }
  const Image im = decode_png(plot_png_bytes({s}, o));
  ASSERT_NE(im, nullptr);
  const auto cols = rows_by_column(im, kBlue);
  int first = -1, last = -1;
  for (int x = 0; x < static_cast<int>(cols.size()); ++x) {
    if (!cols[static_cast<size_t>(x)].empty()) {
      if (first < 0) first = x;
      last = x;
    }
  }
  ASSERT_GE(first, 0) << "no pixel of the series colour";
  EXPECT_GT(last - first, 0.7 * o.width_px) << first << " .. " << last;
  // Every column the line crosses holds the exact colour, on a straight line from one end to
  // the other.
  const double r0 = mean(cols[static_cast<size_t>(first)]), r1 = mean(cols[static_cast<size_t>(last)]);
  EXPECT_GT(r0, r1 + 200);  // rising: the end is higher in the image
  for (int x = first; x <= last; ++x) {
    const auto& c = cols[static_cast<size_t>(x)];
    ASSERT_FALSE(c.empty()) << "column " << x;
    const double expect = r0 + (r1 - r0) * (x - first) / (last - first);
    EXPECT_NEAR(mean(c), expect, 3.0) << "column " << x;
  }
}

TEST(Plot, TwoNamedSeriesGetDistinctColoursAndALegend) {
  const Image im =
      decode_png(plot_png_bytes({decay("train", 100, 3.0, 0.03), decay("val", 100, 4.0, 0.02)}, PlotOptions{}));
  ASSERT_NE(im, nullptr);
  EXPECT_GT(count_color(im, kBlue), 400u);
  EXPECT_GT(count_color(im, kOrange), 400u);
}

TEST(Plot, DecreasingSeriesOnLogAxesFallsAndIsStraight) {
  // y = 10 exp(-i / 20): a straight line on a log axis.
  const Image im = decode_png(plot_png_bytes({decay("", 101, 10.0, 0.05)}, PlotOptions{}));
  ASSERT_NE(im, nullptr);
  const auto cols = rows_by_column(im, kBlue);
  std::vector<int> xs;
  for (int x = 0; x < static_cast<int>(cols.size()); ++x) {
    if (!cols[static_cast<size_t>(x)].empty()) xs.push_back(x);
  }
  ASSERT_GT(xs.size(), 500u);
  const int first = xs.front(), last = xs.back(), mid = (first + last) / 2;
  const double r_first = mean(cols[static_cast<size_t>(first)]);
  const double r_last = mean(cols[static_cast<size_t>(last)]);
  EXPECT_LT(r_first, r_last - 200) << "the first point must be drawn higher (smaller y)";
  ASSERT_FALSE(cols[static_cast<size_t>(mid)].empty());
  EXPECT_NEAR(mean(cols[static_cast<size_t>(mid)]), 0.5 * (r_first + r_last), 4.0);
  // On a linear axis the same curve bends: its middle sits well below the chord.
  PlotOptions lin;
  lin.log_y = false;
  const Image li = decode_png(plot_png_bytes({decay("", 101, 10.0, 0.05)}, lin));
  const auto lc = rows_by_column(li, kBlue);
  std::vector<int> lxs;
  for (int x = 0; x < static_cast<int>(lc.size()); ++x) {
    if (!lc[static_cast<size_t>(x)].empty()) lxs.push_back(x);
  }
  ASSERT_GT(lxs.size(), 500u);
  const int lm = (lxs.front() + lxs.back()) / 2;
  ASSERT_FALSE(lc[static_cast<size_t>(lm)].empty());
  EXPECT_GT(mean(lc[static_cast<size_t>(lm)]),
            0.5 * (mean(lc[static_cast<size_t>(lxs.front())]) + mean(lc[static_cast<size_t>(lxs.back())])) + 50);
}

TEST(Plot, MismatchedLengthsNameTheSeries) {
  Series bad{"val", {0, 1, 2}, {1.0, 0.5}};
  const std::string msg = error_of({decay("train", 10, 1.0, 0.1), bad}, PlotOptions{});
  EXPECT_NE(msg.find("'val'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("index 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3"), std::string::npos) << msg;
}

TEST(Plot, SizesBelow200PixelsAreRejected) {
  PlotOptions o;
  o.width_px = 199;
  EXPECT_NE(error_of({}, o).find("width_px"), std::string::npos);
  o = PlotOptions{};
  o.height_px = 100;
  EXPECT_NE(error_of({}, o).find("height_px"), std::string::npos);
  o = PlotOptions{};
  o.width_px = o.height_px = 200;  // the smallest allowed
  const Image im = decode_png(plot_png_bytes({decay("train", 30, 2.0, 0.1)}, o));
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(gdImageSX(im.get()), 200);
  EXPECT_GT(count_color(im, kBlue), 50u);
}

/// Pixels clearly darker than the light grid: the frame, ticks and text.
size_t dark_pixels(const Image& im) {
  size_t n = 0;
  for (int y = 0; y < gdImageSY(im.get()); ++y) {
    for (int x = 0; x < gdImageSX(im.get()); ++x) {
      const Rgb p = pixel(im, x, y);
      n += (p.r < 0x80 && p.g < 0x80 && p.b < 0x80) ? 1 : 0;
    }
  }
  return n;
}

TEST(Plot, EmptyInputDrawsTheAxesAndANote) {
  for (const bool log_y : {true, false}) {
    PlotOptions o;
    o.log_y = log_y;
    o.title = "nothing yet";
    const std::vector<std::vector<Series>> inputs = {
        {}, {Series{"", {}, {}}}, {Series{"train", {}, {}}, Series{"val", {}, {}}}};
    for (const auto& in : inputs) {
      const std::vector<uint8_t> png = plot_png_bytes(in, o);
      const Image im = decode_png(png);
      ASSERT_NE(im, nullptr);
      EXPECT_EQ(gdImageSX(im.get()), 960);
      EXPECT_GT(dark_pixels(im), 2000u);  // frame, tick labels, title
      // No line; a named empty series still shows its colour in the legend swatch.
      if (in.empty() || in[0].name.empty()) {
        EXPECT_EQ(count_color(im, kBlue), 0u);
      } else {
        EXPECT_LT(count_color(im, kBlue), 100u);
      }
    }
  }
  // Only values a log axis cannot show: also "no data", without a crash.
  const Image im = decode_png(plot_png_bytes({Series{"", {0, 1, 2}, {0.0, -1.0, 0.0}}}, PlotOptions{}));
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(count_color(im, kBlue), 0u);
}

TEST(Plot, SinglePointAndConstantYAreDrawn) {
  for (const bool log_y : {true, false}) {
    PlotOptions o;
    o.log_y = log_y;
    const Image one = decode_png(plot_png_bytes({Series{"", {5}, {0.3}}}, o));
    ASSERT_NE(one, nullptr);
    EXPECT_GT(count_color(one, kBlue), 10u) << "log_y " << log_y;  // a dot

    const Image flat = decode_png(plot_png_bytes({Series{"", {0, 1, 2, 3}, {2.0, 2.0, 2.0, 2.0}}}, o));
    ASSERT_NE(flat, nullptr);
    const auto cols = rows_by_column(flat, kBlue);
    int lo = 1 << 30, hi = -1, ncols = 0;
    for (const auto& c : cols) {
      if (c.empty()) continue;
      ++ncols;
      lo = std::min(lo, *std::min_element(c.begin(), c.end()));
      hi = std::max(hi, *std::max_element(c.begin(), c.end()));
    }
    EXPECT_GT(ncols, 700) << "log_y " << log_y;
    EXPECT_LE(hi - lo, 3) << "a constant series is a horizontal line";
    EXPECT_NEAR(0.5 * (lo + hi), 0.5 * gdImageSY(flat.get()), 60);  // centred vertically
  }
}

TEST(Plot, NonFiniteAndNonPositivePointsAreSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Series s{"", {}, {}};
  for (int i = 0; i < 60; ++i) {
    s.x.push_back(i == 7 ? nan : i);
    double y = 2.0 - 0.03 * i;
    if (i == 20) y = nan;
    if (i == 30) y = inf;
    if (i == 40) y = 0.0;
    if (i == 41) y = -5.0;
    s.y.push_back(y);
  }
  const Image im = decode_png(plot_png_bytes({s}, PlotOptions{}));
  ASSERT_NE(im, nullptr);
  const auto cols = rows_by_column(im, kBlue);
  int n = 0;
  for (const auto& c : cols) n += c.empty() ? 0 : 1;
  EXPECT_GT(n, 600);
}

TEST(Plot, ManySeriesRenderWithTheirColours) {
  std::vector<Series> many;
  for (int i = 0; i < 14; ++i) many.push_back(decay("s" + std::to_string(i), 40, 1.0 + i, 0.05));
  const Image im = decode_png(plot_png_bytes(many, PlotOptions{}));
  ASSERT_NE(im, nullptr);
  EXPECT_GT(count_color(im, kBlue), 100u);
  EXPECT_GT(count_color(im, kOrange), 100u);
}

TEST(PlotFile, WritesAtomicallyAndNamesAnUnwritablePath) {
  const std::string dir = test::make_temp_dir("viz_plot");
  const std::string path = dir + "/loss.png";
  PlotOptions o;
  o.title = "run";
  const std::vector<Series> in = {decay("train", 80, 3.0, 0.04)};
  plot_png(in, path, o);
  plot_png(in, path, o);  // over an existing file
  EXPECT_EQ(read_all(path), plot_png_bytes(in, o));
  EXPECT_FALSE(std::ifstream(path + ".partial").good()) << "the temp file must be gone";

  const std::string bad = "/nonexistent-dir-for-viz-test/loss.png";
  try {
    plot_png(in, bad, o);
    FAIL() << "expected itraj::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace itraj::viz
