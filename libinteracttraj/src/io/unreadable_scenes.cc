#include "interacttraj/io/unreadable_scenes.h"

#include "interacttraj/core/error.h"

namespace itraj::io {

void UnreadableScenes::add(const std::string& shard, int64_t index, const std::string& reason) {
  Tally& t = by_shard_[shard];
  if (t.count++ == 0) {
    t.first_index = index;
    t.first_reason = reason;
  }
}

int64_t UnreadableScenes::total() const {
  int64_t n = 0;
  for (const auto& [path, t] : by_shard_) n += t.count;
  return n;
}

std::vector<std::pair<std::string, std::string>> UnreadableScenes::summaries(const std::string& noun) const {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(by_shard_.size());
  for (const auto& [path, t] : by_shard_) {
    out.emplace_back(path, format("%lld %s(s) could not be read and were left out; the first, %s %lld: %s",
                                  static_cast<long long>(t.count), noun.c_str(), noun.c_str(),
                                  static_cast<long long>(t.first_index), t.first_reason.c_str()));
  }
  return out;
}

}  // namespace itraj::io
