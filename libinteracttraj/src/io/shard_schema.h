// The on-disk layout of a shard (schema_version 2) in one place, shared by the writer and the
// reader; docs/data-format.md ("Shard layout") describes the same tables in prose.
//
// A shard is a set of TABLES (HDF5 groups). Each table is a set of COLUMNS (1-D or 2-D chunked
// datasets with the same number of rows). The rows of every table except `scenes` are the
// concatenation over scenes; `<table>/scene_offset` [num_scenes + 1] int64 gives scene i the rows
// [scene_offset[i], scene_offset[i + 1]). `scenes` has exactly one row per scene.
#pragma once

#include <cstdint>
#include <vector>

namespace itraj::io::schema {

enum class Dtype : int8_t { kI8, kU8, kI32, kI64, kF64, kStr };

struct ColumnSpec {
  const char* name;
  Dtype dtype;
  int width;            ///< 1: shape [rows]; > 1: shape [rows, width]
  const char* columns;  ///< for width > 1: the meaning of each column, comma separated
};

struct TableSpec {
  const char* name;       ///< group path, e.g. "map/lanes"
  bool has_scene_offset;  ///< false only for "scenes"
  std::vector<ColumnSpec> columns;
};

inline constexpr const char* kSceneOffset = "scene_offset";

/// Uncompressed bytes per chunk that chunk shapes aim at: big enough for deflate to work well,
/// small enough that one scene touches at most ceil(rows / chunk_rows) + 1 chunks per column.
inline constexpr int64_t kChunkBytes = 64 * 1024;

// Root attribute names.
inline constexpr const char* kAttrMagic = "magic";
inline constexpr const char* kAttrSchemaVersion = "schema_version";
inline constexpr const char* kAttrNumScenes = "num_scenes";
inline constexpr const char* kAttrSource = "source";
inline constexpr const char* kAttrConverterVersion = "converter_version";
inline constexpr const char* kAttrCreatedBy = "created_by";
inline constexpr const char* kAttrCompressionLevel = "compression_level";
inline constexpr const char* kAttrWindowLength = "window_length_s";
inline constexpr const char* kAttrWindowStride = "window_stride_s";
inline constexpr const char* kAttrWindowMaxVehicles = "window_max_vehicles";
inline constexpr const char* kAttrWindowRange = "window_range_m";
inline constexpr const char* kAttrWindowStart = "window_start_s";
inline constexpr const char* kAttrColumns = "columns";  // on 2-D datasets
/// "fletcher32" when every dataset carries HDF5's Fletcher-32 filter (every shard written by
/// 0.1.0 from 2026-12-22 on); absent in older schema-2 shards, which are read unchecked.
inline constexpr const char* kAttrChecksum = "checksum";
inline constexpr const char* kChecksumFletcher32 = "fletcher32";

/// Every table of schema_version 2, in the order the writer creates them.
const std::vector<TableSpec>& tables();

}  // namespace itraj::io::schema
