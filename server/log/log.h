// Structured logs: one JSON object per line on stderr, so `jq` and log shippers read them
// without a parser of ours. Every line has "ts" (UTC, ISO 8601 with milliseconds), "level" and
// "msg"; request lines add request_id, method, peer, session, dataset, code and timings.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"

namespace clearflow::server::log {

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

// "debug", "info", "warn", "error" or "off"; InvalidArgument naming the choices otherwise.
absl::StatusOr<Level> ParseLevel(std::string_view name);
std::string_view LevelName(Level level);

// Lines below `level` are dropped. Default kInfo. Thread-safe.
void SetLevel(Level level);
bool Enabled(Level level);

// Writes {"ts":..., "level":..., "msg": msg, ...fields} as one line (one write, so lines
// from concurrent requests never interleave). `fields` must be a JSON object or null.
void Write(Level level, std::string_view msg, nlohmann::ordered_json fields = nullptr);

inline void Info(std::string_view msg, nlohmann::ordered_json fields = nullptr) {
  Write(Level::kInfo, msg, std::move(fields));
}
inline void Warn(std::string_view msg, nlohmann::ordered_json fields = nullptr) {
  Write(Level::kWarn, msg, std::move(fields));
}
inline void Error(std::string_view msg, nlohmann::ordered_json fields = nullptr) {
  Write(Level::kError, msg, std::move(fields));
}

}  // namespace clearflow::server::log
