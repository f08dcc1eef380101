// File output (viz/render.h): the encoded bytes to a .png or .gif file.
#include "interacttraj/viz/render.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "interacttraj/core/error.h"

namespace itraj::viz {

using scene::Scene;

namespace {

/// Opens the output first so an unwritable path fails before any rendering; removes a partly
/// written file on failure.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path) : path_(path) {
    ITRAJ_CHECK(!path.empty(), "viz: output path is empty");
    f_ = std::fopen(path.c_str(), "wb");
    ITRAJ_CHECK(f_ != nullptr, "viz: cannot write image '%s': %s", path.c_str(), std::strerror(errno));
  }
  ~OutputFile() {
    if (f_) {
      std::fclose(f_);
      std::remove(path_.c_str());
    }
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  void write_and_close(const std::vector<uint8_t>& bytes) {
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f_);
    const int err = n == bytes.size() ? 0 : errno;
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (n != bytes.size() || rc != 0) {
      std::remove(path_.c_str());
      ITRAJ_FAIL("viz: writing image '%s' failed: %s", path_.c_str(), std::strerror(err ? err : errno));
    }
  }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

}  // namespace

void render_png(const Scene& scene, const std::string& path, const RenderOptions& options, const Scene* overlay) {
  OutputFile f(path);
  f.write_and_close(render_png_bytes(scene, options, overlay));
}

void render_gif(const Scene& scene, const std::string& path, const RenderOptions& options, const Scene* overlay) {
  OutputFile f(path);
  f.write_and_close(render_gif_bytes(scene, options, overlay));
}

ImageFormat format_for_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  std::string ext =
      dot == std::string::npos || (slash != std::string::npos && dot < slash) ? std::string() : path.substr(dot);
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".gif") return ImageFormat::kGif;
  ITRAJ_FAIL(
      "viz: output '%s': unknown image extension '%s' (expected .png for a still or .gif "
      "for an animation)",
      path.c_str(), ext.c_str());
}

void render_file(const Scene& scene, const std::string& path, const RenderOptions& options, const Scene* overlay) {
  switch (format_for_path(path)) {
    case ImageFormat::kPng:
      render_png(scene, path, options, overlay);
      return;
    case ImageFormat::kGif:
      render_gif(scene, path, options, overlay);
      return;
  }
}

}  // namespace itraj::viz
