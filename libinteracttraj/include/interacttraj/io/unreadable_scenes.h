// Scenes that could not be read from shards that did open (a checksum mismatch, a damaged
// layout), tallied per shard for `--on-bad-shard skip`: how many, and the first failure. One tally
// for evaluate, build-map-library and train's loader, so that all three report a damaged shard in
// the same words.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace itraj::io {

/// Not thread-safe: callers that read from several threads hold their own lock around add().
class UnreadableScenes {
 public:
  struct Tally {
    int64_t count = 0;        ///< scenes of the shard recorded (a loader's epochs count again)
    int64_t first_index = 0;  ///< the first one recorded
    std::string first_reason;
  };

  /// Scene (or window) `index` of `shard` could not be read, for `reason` (the reader's message).
  void add(const std::string& shard, int64_t index, const std::string& reason);

  [[nodiscard]] bool empty() const { return by_shard_.empty(); }
  /// Scenes recorded over every shard.
  [[nodiscard]] int64_t total() const;
  /// Per shard, in the order of their paths.
  [[nodiscard]] const std::map<std::string, Tally>& by_shard() const { return by_shard_; }
  /// Per shard, in the order of their paths: (path, "N scene(s) could not be read and were left
  /// out; the first, scene K: reason"), `noun` naming what was read ("scene", "window").
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> summaries(const std::string& noun = "scene") const;

 private:
  std::map<std::string, Tally> by_shard_;
};

}  // namespace itraj::io
