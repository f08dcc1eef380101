// HDF5 shards: many Scenes in one compressed file, variable agent and lane counts, no padding.
// Scene i is read without reading the rest of the file. The on-disk layout is specified in
// docs/data-format.md (magic, schema_version, windowing options, provenance).
//
// Frames and units are those of the Scene (scene/scene.h): a shard stores exactly what it was
// given, and ShardReader::read(i) returns a Scene equal (operator==) to the one written.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/scene/scene.h"
#include "interacttraj/scene/window.h"

namespace itraj::io {

inline constexpr const char* kShardMagic = "interacttraj-shard";
inline constexpr int32_t kShardSchemaVersion = 1;

/// What a shard records about how its scenes were made (written as file attributes).
struct ShardInfo {
  std::string source;                 ///< "womd", "sumo", "nuplan", ...
  scene::WindowOptions window;        ///< the windowing options used
  std::string converter_version;      ///< interacttraj version that wrote it
  std::string created_by;             ///< free text, e.g. the command line
};

/// Writes scenes one by one; the file is valid and readable after close() (also called by the
/// destructor). A shard is written to "<path>.partial" and renamed on close, so a crash never
/// leaves a half-written file under the final name.
class ShardWriter {
 public:
  ShardWriter(const std::string& path, const ShardInfo& info, int compression_level = 4);
  ~ShardWriter();
  ShardWriter(const ShardWriter&) = delete;
  ShardWriter& operator=(const ShardWriter&) = delete;

  /// Appends a scene (validated first; throws itraj::Error naming the scene on bad input).
  void write(const scene::Scene& scene);
  [[nodiscard]] int64_t num_scenes() const;
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Random access to the scenes of a shard. Throws itraj::Error on a missing file, a wrong magic or
/// an unsupported schema_version (with a hint to re-run preprocess).
class ShardReader {
 public:
  explicit ShardReader(const std::string& path);
  ~ShardReader();
  ShardReader(const ShardReader&) = delete;
  ShardReader& operator=(const ShardReader&) = delete;

  [[nodiscard]] int64_t num_scenes() const;
  [[nodiscard]] const ShardInfo& info() const;
  /// Scene i in [0, num_scenes()); reads only that scene's rows.
  [[nodiscard]] scene::Scene read(int64_t i) const;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The shard files (*.h5) of a directory, sorted by name; a file path is returned as is.
[[nodiscard]] std::vector<std::string> list_shards(const std::string& dir_or_file);

}  // namespace itraj::io
