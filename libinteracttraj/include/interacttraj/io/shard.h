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
inline constexpr int32_t kShardSchemaVersion = 2;  // 2: labels/junction_passages/roundabout

/// What a shard records about how its scenes were made (written as file attributes).
struct ShardInfo {
  std::string source;             ///< "womd", "sumo", "nuplan", ...
  scene::WindowOptions window;    ///< the windowing options used
  std::string converter_version;  ///< interacttraj version that wrote it
  std::string created_by;         ///< free text, e.g. the command line
};

/// Writes scenes one by one; the file is valid and readable after close() (also called by the
/// destructor). A shard is written to "<path>.partial" and renamed on close, so a crash never
/// leaves a half-written file under the final name.
///
///   * `compression_level`: deflate level in [0, 9] (with the shuffle filter); 0 = uncompressed.
///     Every dataset also carries HDF5's Fletcher-32 filter, last in the pipeline, so a chunk
///     damaged on disk is detected when it is read (ShardReader::checksummed()).
///   * An existing file at `path` is replaced on close (not before).
///   * `info.window` is validated; an empty `info.converter_version` is recorded as
///     itraj::kVersion (core/version.h).
///   * write() after close() throws; close() twice is a no-op. If close() fails (disk full, ...)
///     the data stay in "<path>.partial" and the error is thrown.
///   * The destructor closes (and renames) like close(), except while the stack unwinds from an
///     exception thrown after construction: then the incomplete shard is left as
///     "<path>.partial". Errors in the destructor are printed to stderr, never thrown.
///   * Strings (agent names, lane-change reasons, provenance) may hold any bytes except NUL.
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

/// Random access to the scenes of a shard. The constructor reads only the file attributes and
/// the dataset shapes; read(i) reads only scene i's rows (a few chunks of each dataset).
///
/// Throws itraj::Error naming the file on: a missing file, a file that is not HDF5, a wrong or
/// missing magic, a schema_version other than kShardSchemaVersion (with a hint to re-run
/// preprocess), a shard whose writer never closed it, an inconsistent layout, and (read) an
/// index outside [0, num_scenes()).
///
/// Threads: the Debian HDF5 build is thread-safe (one global lock), so concurrent read() calls
/// are correct but serialised; use one reader per worker process for parallel loading.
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
  /// True when the writer put a Fletcher-32 checksum on every chunk (root attribute
  /// checksum = "fletcher32"; shards written before 2026-12-22 have none). A chunk whose bytes no
  /// longer match its checksum makes read() throw an itraj::Error that names the file and the dataset
  /// (e.g. "agents/length_m") and says "checksum mismatch".
  [[nodiscard]] bool checksummed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The shard files (*.h5, not "*.h5.partial") directly inside a directory, sorted by name (empty
/// when there are none); a file path is returned as is. Throws when the path does not exist.
[[nodiscard]] std::vector<std::string> list_shards(const std::string& dir_or_file);

}  // namespace itraj::io
