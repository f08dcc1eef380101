#include "interacttraj/io/shard_sequence.h"

#include <filesystem>
#include <utility>

#include "interacttraj/core/error.h"

namespace itraj::io {

ShardSequence::ShardSequence(std::string dir, std::string stem, ShardInfo info, int scenes_per_shard,
                             int compression_level)
    : dir_(std::move(dir)),
      stem_(std::move(stem)),
      info_(std::move(info)),
      per_shard_(scenes_per_shard),
      level_(compression_level) {
  ITRAJ_CHECK(per_shard_ >= 1, "shards of '%s': scenes per shard must be >= 1, found %d", stem_.c_str(), per_shard_);
}

ShardSequence::~ShardSequence() {
  try {
    close();
  } catch (...) {
  }
}

void ShardSequence::write(const scene::Scene& scene) {
  if (!writer_ || writer_->num_scenes() >= per_shard_) {
    close();
    const std::string name = format("%s-%05zu.h5", stem_.c_str(), entries_.size());
    writer_ = std::make_unique<ShardWriter>((std::filesystem::path(dir_) / name).string(), info_, level_);
    entries_.push_back({name, 0});
  }
  writer_->write(scene);
  entries_.back().scenes += 1;
}

void ShardSequence::close() {
  if (writer_) {
    writer_->close();
    writer_.reset();
  }
}

}  // namespace itraj::io
