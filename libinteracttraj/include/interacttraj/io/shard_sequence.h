// A sequence of shards DIR/<stem>-00000.h5, <stem>-00001.h5, ...: scenes are appended to the
// current shard, and a new one is started when it holds scenes_per_shard (the rotation that
// preprocess and sumo-corpus share).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interacttraj/io/shard.h"
#include "interacttraj/scene/scene.h"

namespace itraj::io {

class ShardSequence {
 public:
  struct Entry {
    std::string name;  ///< file name, relative to the directory
    int64_t scenes = 0;
  };

  /// Nothing is created until the first write (the directory must exist by then).
  ShardSequence(std::string dir, std::string stem, ShardInfo info, int scenes_per_shard, int compression_level);
  /// Closes the open shard; an error closing it is swallowed (call close() to see it).
  ~ShardSequence();
  ShardSequence(const ShardSequence&) = delete;
  ShardSequence& operator=(const ShardSequence&) = delete;

  /// Appends a scene (ShardWriter::write), first starting a new shard when the current one is
  /// full or none is open.
  void write(const scene::Scene& scene);
  /// Closes the open shard (if any); a later write starts the next one.
  void close();
  /// The shards started so far, in order, with the scenes written to each.
  [[nodiscard]] const std::vector<Entry>& shards() const { return entries_; }

 private:
  std::string dir_, stem_;
  ShardInfo info_;
  int per_shard_, level_;
  std::unique_ptr<ShardWriter> writer_;
  std::vector<Entry> entries_;
};

}  // namespace itraj::io
