// preprocess: source files -> windows (scene/window.h) -> HDF5 shards (io/shard.h) + a manifest.
//
// The driver behind build/bin/preprocess. Each input is read by its source's reader
// (womd_reader.h, sumo_reader.h, nuplan_reader.h), every source scene is cut into windows, and
// the windows are written to shards named "<input stem>-NNNNN.h5" in the output directory,
// at most `scenes_per_shard` per shard. A record that cannot be read (truncated, bad CRC,
// unparsable, inconsistent) is skipped and listed in the manifest with its file, byte offset and
// reason; everything else still converts.
//
// DIR/manifest.json (docs/data-format.md, "Manifest"):
//   { "schema": "interacttraj-manifest", "version": 1, "source": "womd", "records_read": N,
//     "scenes_written": N, "shards": [{"path": "x-00000.h5", "scenes": N}, ...],
//     "skipped": [{"file": ..., "offset": ..., "reason": ...}, ...], "window": {...},
//     "inputs": [...], "bytes_read": N, "seconds": S, "command": "..." }
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "interacttraj/scene/window.h"

namespace itraj::dataprep {

struct PreprocessOptions {
  std::string source;               ///< "womd", "sumo" or "nuplan"
  std::vector<std::string> inputs;  ///< womd: files or glob patterns (expanded, sorted)
  // sumo
  std::string sumo_net, sumo_fcd, sumo_lanechanges, sumo_ssm, sumo_routes;
  // nuplan
  std::string nuplan_db, nuplan_map;

  scene::WindowOptions window;
  std::string output_dir;
  int threads = 1;  ///< input files converted in parallel
  int scenes_per_shard = 1000;
  int compression_level = 1;  ///< deflate level of the shards (1: ~25% faster than 4, ~2% larger)
  bool overwrite = false;     ///< replace an existing manifest.json in output_dir
  std::string command_line;   ///< recorded in the manifest and the shards
  /// Throws itraj::Error naming the bad option.
  void validate() const;
};

struct SkippedRecord {
  std::string file;
  int64_t offset = -1;  ///< byte offset of the record, -1 when not applicable
  std::string reason;
};

struct ShardEntry {
  std::string path;  ///< relative to output_dir
  int64_t scenes = 0;
};

struct PreprocessResult {
  int64_t records_read = 0;    ///< source records seen (converted + skipped)
  int64_t source_scenes = 0;   ///< records converted to a source scene
  int64_t scenes_written = 0;  ///< windows written
  int64_t bytes_read = 0;      ///< size of the input files
  double seconds = 0.0;
  std::vector<ShardEntry> shards;
  std::vector<SkippedRecord> skipped;
};

/// Runs the whole conversion and writes DIR/manifest.json. Throws itraj::Error for bad options,
/// missing inputs or an existing manifest without `overwrite` (nothing is overwritten then).
PreprocessResult preprocess(const PreprocessOptions& options);

/// Expands glob patterns (a plain existing path is kept); throws when a pattern matches nothing.
[[nodiscard]] std::vector<std::string> expand_inputs(const std::vector<std::string>& patterns);

}  // namespace itraj::dataprep
