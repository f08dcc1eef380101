// Encoding (viz/render.h): the drawn canvases as PNG and animated-GIF bytes.
#include "interacttraj/viz/render.h"

#include <gd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <unordered_map>

#include "interacttraj/core/error.h"
#include "viz/canvas.h"
#include "viz/renderer.h"

namespace itraj::viz {

using detail::Canvas;
using detail::Renderer;
using scene::Scene;

namespace {

struct GdFree {
  void operator()(void* p) const { gdFree(p); }
};

std::vector<uint8_t> take_gd_bytes(void* data, int size, const char* what) {
  ITRAJ_CHECK(data != nullptr && size > 0, "viz: libgd failed to encode the %s", what);
  std::unique_ptr<void, GdFree> owned(data);
  const auto* b = static_cast<const uint8_t*>(data);
  return std::vector<uint8_t>(b, b + size);
}

struct GdImageFree {
  void operator()(gdImagePtr p) const { gdImageDestroy(p); }
};
using GdImage = std::unique_ptr<gdImageStruct, GdImageFree>;

/// The GIF's one global palette: the renderer's exact colours first, then colours quantised from
/// the still (which holds every map colour, trail tint and antialiased edge), then one unused entry
/// reserved as the transparent index gd uses to skip pixels that did not change between frames.
class GifPalette {
 public:
  GifPalette(const std::vector<Rgb>& keys, const Canvas& sample) {
    for (Rgb k : keys) add(k);
    const int room = 255 - static_cast<int>(colors_.size());
    if (room > 0) {
      GdImage q(gdImageCreatePaletteFromTrueColor(sample.image(), 0, room));
      ITRAJ_CHECK(q != nullptr, "viz: libgd failed to quantise the GIF palette");
      for (int i = 0; i < q->colorsTotal && static_cast<int>(colors_.size()) < 255; ++i) {
        add(Rgb{static_cast<uint8_t>(q->red[i]), static_cast<uint8_t>(q->green[i]), static_cast<uint8_t>(q->blue[i])});
      }
    }
  }

  /// The palette index of every pixel of the canvas, row-major.
  [[nodiscard]] std::vector<uint8_t> indices(const Canvas& c) {
    std::vector<uint8_t> out(static_cast<size_t>(c.width()) * static_cast<size_t>(c.height()));
    int last_px = -1, last_idx = 0;
    size_t k = 0;
    for (int y = 0; y < c.height(); ++y) {
      const int* row = c.image()->tpixels[y];
      for (int x = 0; x < c.width(); ++x, ++k) {
        const int v = row[x] & 0xFFFFFF;
        if (v != last_px) {
          last_px = v;
          last_idx = index_of(v);
        }
        out[k] = static_cast<uint8_t>(last_idx);
      }
    }
    return out;
  }

  /// An empty palette image holding exactly this palette, plus the transparent entry.
  [[nodiscard]] GdImage image(int w, int h) const {
    GdImage im(gdImageCreate(w, h));
    ITRAJ_CHECK(im != nullptr, "viz: libgd could not allocate a %d x %d GIF frame", w, h);
    for (Rgb k : colors_) gdImageColorAllocate(im.get(), k.r, k.g, k.b);
    gdImageColorTransparent(im.get(), gdImageColorAllocate(im.get(), 0x01, 0x02, 0x03));
    return im;
  }
  [[nodiscard]] int transparent() const { return static_cast<int>(colors_.size()); }

 private:
  void add(Rgb c) {
    if (std::find(colors_.begin(), colors_.end(), c) == colors_.end()) colors_.push_back(c);
  }
  int index_of(int rgb) {
    const auto it = cache_.find(rgb);
    if (it != cache_.end()) return it->second;
    const int r = (rgb >> 16) & 0xFF, g = (rgb >> 8) & 0xFF, b = rgb & 0xFF;
    int best = 0;
    long best_d = std::numeric_limits<long>::max();
    for (size_t i = 0; i < colors_.size(); ++i) {
      const long dr = r - colors_[i].r, dg = g - colors_[i].g, db = b - colors_[i].b;
      const long d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;  // rough perceptual weights
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    cache_.emplace(rgb, best);
    return best;
  }
  std::vector<Rgb> colors_;
  std::unordered_map<int, int> cache_;
};

}  // namespace

std::vector<uint8_t> render_png_bytes(const Scene& scene, const RenderOptions& options, const Scene* overlay) {
  const Renderer r(scene, options, overlay);
  const Canvas still = r.render_still();
  int size = 0;
  void* data = gdImagePngPtrEx(still.image(), &size, 6);
  return take_gd_bytes(data, size, "PNG");
}

std::vector<uint8_t> render_gif_bytes(const Scene& scene, const RenderOptions& options, const Scene* overlay) {
  const Renderer r(scene, options, overlay);
  const int ss = r.supersample();
  const Canvas background = r.draw_static();
  GifPalette palette(r.key_colors(), r.render_still());

  // GIF delays are in 1/100 s; a frame every gif_step_stride steps plays the window in real time.
  const int stride = options.gif_step_stride;
  const int delay_cs = std::max(1, static_cast<int>(std::lround(100.0 * scene.dt_s * stride)));

  std::vector<uint8_t> out;
  // gd's *Ptr calls return a malloc'ed chunk and its size through the out-parameter.
  auto append = [&](void* data, const int& size) {
    const std::vector<uint8_t> b = take_gd_bytes(data, size, "GIF");
    out.insert(out.end(), b.begin(), b.end());
  };
  Canvas work(background.width(), background.height());
  const int w = options.width_px;
  std::vector<uint8_t> previous, current;
  int size = 0;
  for (int t = 0; t < scene.num_steps; t += stride) {
    work.copy_from(background);
    r.draw_dynamic(work, t, t, /*still=*/false);
    Canvas frame = work.downsample(ss);
    r.draw_annotations(frame, t, /*still=*/false, t * scene.dt_s);
    current = palette.indices(frame);
    GdImage im;
    int left = 0, top = 0;
    if (previous.empty()) {  // the first frame, whole
      im = palette.image(frame.width(), frame.height());
      for (int y = 0; y < frame.height(); ++y) {
        std::memcpy(im->pixels[y], &current[static_cast<size_t>(y) * w], static_cast<size_t>(w));
      }
      void* head = gdImageGifAnimBeginPtr(im.get(), &size, /*GlobalCM=*/1, /*Loops=*/0);
      append(head, size);
    } else {
      // Later frames: only the rectangle that changed, unchanged pixels in it transparent (the
      // previous frame shows through: disposal "none").
      int x0 = w, y0 = frame.height(), x1 = -1, y1 = -1;
      for (int y = 0; y < frame.height(); ++y) {
        const size_t row = static_cast<size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
          if (current[row + x] != previous[row + x]) {
            x0 = std::min(x0, x);
            x1 = std::max(x1, x);
            y0 = std::min(y0, y);
            y1 = std::max(y1, y);
          }
        }
      }
      if (x1 < 0) x0 = x1 = y0 = y1 = 0;  // nothing changed: one transparent pixel
      im = palette.image(x1 - x0 + 1, y1 - y0 + 1);
      for (int y = y0; y <= y1; ++y) {
        const size_t row = static_cast<size_t>(y) * w;
        for (int x = x0; x <= x1; ++x) {
          const bool same = current[row + x] == previous[row + x];
          im->pixels[y - y0][x - x0] = static_cast<unsigned char>(same ? palette.transparent() : current[row + x]);
        }
      }
      left = x0;
      top = y0;
    }
    void* chunk = gdImageGifAnimAddPtr(im.get(), &size, /*LocalCM=*/0, left, top, delay_cs, gdDisposalNone, nullptr);
    append(chunk, size);
    std::swap(previous, current);
  }
  void* tail = gdImageGifAnimEndPtr(&size);
  append(tail, size);
  return out;
}

}  // namespace itraj::viz
