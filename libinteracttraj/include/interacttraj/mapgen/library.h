// The map library: the maps of real windows stored with their map codes, and retrieval of the
// nearest map for a requested code (docs/maps.md, "The map library").
//
// On disk a library is a directory LIB holding
//   LIB/maps.h5     an interacttraj shard (io/shard.h) of map-only scenes: scene i is window i's
//                   map in its window frame (the ego at the origin heading +x at step 0) with one
//                   agent, the ego, and one step (its step-0 state);
//   LIB/index.json  {"format": "interacttraj-map-library", "version": 1, "maps_file": "maps.h5",
//                    "num_maps": M, "code_options": {...}, "maps": [{"code": [6 ints], ...}, ...]}
//                   entry i describes scene i of maps.h5 (its code under code_options, where it
//                   came from).
//
// Retrieval returns maps in the frame the codes assume, moved so that the ego sits on the
// centreline of the requested ego lane where the retrieved road has that many lanes.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "interacttraj/codes/code_book.h"
#include "interacttraj/codes/codes.h"
#include "interacttraj/geometry/vec2.h"
#include "interacttraj/scene/scene.h"

namespace itraj::mapgen {

inline constexpr const char* kLibraryFormat = "interacttraj-map-library";
inline constexpr int kLibraryVersion = 1;
inline constexpr const char* kLibraryIndexFile = "index.json";
inline constexpr const char* kLibraryMapsFile = "maps.h5";

/// Weights of the six map-code dims in the retrieval distance.
using MapCodeWeights = std::array<double, codes::kMapCodeLength>;
/// The reference's weights (inference.py's map_vec_distance): the intersection distance counts
/// double.
inline constexpr MapCodeWeights kReferenceWeights = {1, 1, 1, 1, 2, 1};

/// Weighted L1 distance between two map codes: sum_j w_j |a_j - b_j|, except dim 4 when exactly
/// one of the two has no intersection (-1): then that term is w_4 * (max bin + 1), as far as an
/// intersection can be from another plus one (the reference subtracts the raw -1, which puts "no
/// intersection" next to bin 0). Symmetric; 0 iff a == b (for positive weights).
[[nodiscard]] double map_code_distance(const codes::MapCode& a, const codes::MapCode& b, const MapCodeWeights& w,
                                       const codes::CodeOptions& options);

/// The distance retrieval ranks by: map_code_distance(want, have') where have' is `have` with its
/// ego lane set to min(want.ego_lane, have.same_direction_lanes), the lane retrieval moves the
/// ego to.
[[nodiscard]] double retrieval_distance(const codes::MapCode& want, const codes::MapCode& have, const MapCodeWeights& w,
                                        const codes::CodeOptions& options);

/// One map of a library and where it came from.
struct LibraryEntry {
  codes::MapCode code;  ///< Psi's map code of the window (under the library's code options)
  std::string source;   ///< "womd", "sumo", "nuplan", ... (the window's provenance)
  std::string scenario_id;
  std::string file;          ///< the shard the window was read from
  int64_t scene = -1;        ///< index of the window in that shard
  int32_t window_start = 0;  ///< step of the source scenario that is the window's step 0
  int64_t ego_lane_id = -1;  ///< the lane Psi matched to the ego (-1: none)
};

/// Building a library.
struct LibraryBuildOptions {
  codes::CodeOptions codes;   ///< the options the codes are computed (and later compared) with
  int64_t max_maps = -1;      ///< stop after this many maps (-1: every window)
  bool progress = true;       ///< draw an itraj::ProgressBar (on a terminal only)
  std::string created_by;     ///< free text recorded in the index (e.g. the command line)
  int compression_level = 4;  ///< maps.h5 deflate level
  /// An input shard that cannot be opened: "error" stops with an itraj::Error naming it; "skip"
  /// leaves it out and lists it in LibraryBuildReport::skipped_shards.
  std::string on_bad_shard = "error";
};

/// What build_map_library did.
struct LibraryBuildReport {
  int64_t shards = 0;                                               ///< shard files read
  int64_t scenes_seen = 0;                                          ///< windows looked at
  int64_t maps = 0;                                                 ///< maps stored
  int64_t skipped = 0;                                              ///< windows whose map code could not be computed
  std::vector<std::string> skip_reasons;                            ///< the first few reasons
  std::vector<std::pair<std::string, std::string>> skipped_shards;  ///< (file, reason) left out by "skip"
  std::map<std::array<int, codes::kMapCodeLength>, int64_t> histogram;  ///< code -> maps
};

/// Reads every scene of every shard in `inputs` (files or directories, io::list_shards), computes
/// its map code with codes::extract_map_code (a scene that is not in its ego frame is moved there
/// first) and writes the library directory `output_dir` (created if needed; an existing library
/// there is replaced). A window whose code cannot be computed (ego not valid at step 0) is
/// skipped and counted. Throws itraj::Error when an input cannot be read or when no map was
/// stored (naming the inputs).
LibraryBuildReport build_map_library(const std::vector<std::string>& inputs, const std::string& output_dir,
                                     const LibraryBuildOptions& options = {});

/// A map returned by retrieval.
struct RetrievedMap {
  /// The map in the frame the codes assume: the ego at the origin heading +x; where `shifted`,
  /// the origin is on the centreline of the requested ego lane.
  scene::Map map;
  codes::MapCode code;            ///< Psi's code of `map` (what the caller actually gets)
  codes::MapCode library_code;    ///< the stored code of the entry
  double distance = 0.0;          ///< map_code_distance(want, code)
  double ranking_distance = 0.0;  ///< retrieval_distance(want, library_code), what it was ranked by
  int64_t index = -1;             ///< the entry
  LibraryEntry entry;
  bool shifted = false;  ///< the ego was moved to another lane
  /// Stored window frame -> returned frame (identity when not shifted).
  geometry::Transform2d transform;
};

/// A library opened for retrieval. The constructor reads and checks the index and opens maps.h5
/// (reading only its attributes); maps are read on demand.
///
/// Throws itraj::Error naming the file on: a missing directory, index or maps file; an index that
/// is not JSON, has the wrong format name or version, lacks a field or has a malformed entry
/// (naming the entry); an index and a maps file whose counts differ; a library with no maps.
class MapLibrary {
 public:
  explicit MapLibrary(const std::string& dir);
  ~MapLibrary();
  MapLibrary(const MapLibrary&) = delete;
  MapLibrary& operator=(const MapLibrary&) = delete;
  MapLibrary(MapLibrary&&) noexcept;
  MapLibrary& operator=(MapLibrary&&) noexcept;

  [[nodiscard]] int64_t size() const;
  [[nodiscard]] const std::vector<LibraryEntry>& entries() const;
  /// The code options the library was built with (map-code fields from the index, the rest
  /// default). Retrieval computes and compares codes under these.
  [[nodiscard]] const codes::CodeOptions& options() const;
  [[nodiscard]] const std::string& path() const;

  /// Entry i's map as stored (its window frame). i in [0, size()).
  [[nodiscard]] scene::Map map(int64_t i) const;

  /// The entry nearest to `want` by retrieval_distance (ties: the lowest index), returned with
  /// the ego moved to lane min(want.ego_lane, its lane count) when that differs from the stored
  /// one (see docs/maps.md for the move; it is kept only when it does not increase the distance).
  [[nodiscard]] RetrievedMap nearest(const codes::MapCode& want,
                                     const MapCodeWeights& weights = kReferenceWeights) const;
  /// Entry i returned as nearest() would return it for `want`.
  [[nodiscard]] RetrievedMap retrieve(int64_t i, const codes::MapCode& want,
                                      const MapCodeWeights& weights = kReferenceWeights) const;
  /// The k nearest entries (index, ranking distance), nearest first, ties by index.
  [[nodiscard]] std::vector<std::pair<int64_t, double>> ranked(const codes::MapCode& want, int64_t k,
                                                               const MapCodeWeights& weights = kReferenceWeights) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace itraj::mapgen
