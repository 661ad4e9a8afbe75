// The clutter figures of the glyph stages that do not depend on the threshold (the regular grid
// of every sample, relevance without pruning), kept per request shape: a client sweeping tau
// pays one ray-query pass per call instead of three. Bounded (oldest out first); thread-safe.
#pragma once

#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "clearflow/v1/glyphs.pb.h"

namespace clearflow::server {

class GlyphClutterCache {
 public:
  static constexpr size_t kCapacity = 256;

  std::optional<v1::GlyphClutterStage> Find(const std::string& key) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  void Put(const std::string& key, const v1::GlyphClutterStage& stage) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.emplace(key, stage).second) order_.push_back(key);
    while (order_.size() > kCapacity) {
      entries_.erase(order_.front());
      order_.pop_front();
    }
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, v1::GlyphClutterStage> entries_;
  std::deque<std::string> order_;
};

}  // namespace clearflow::server
