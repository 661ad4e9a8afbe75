#include "server/log/log.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <mutex>
#include <string>

#include "absl/strings/str_cat.h"

namespace clearflow::server::log {
namespace {

std::atomic<int> g_level{int(Level::kInfo)};

std::string Timestamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, int(ms));
  return buffer;
}

}  // namespace

absl::StatusOr<Level> ParseLevel(std::string_view name) {
  for (Level level : {Level::kDebug, Level::kInfo, Level::kWarn, Level::kError, Level::kOff})
    if (name == LevelName(level)) return level;
  return absl::InvalidArgumentError(absl::StrCat(
      "log level must be one of debug, info, warn, error, off; got '", std::string(name), "'"));
}

std::string_view LevelName(Level level) {
  switch (level) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "warn";
    case Level::kError: return "error";
    case Level::kOff: return "off";
  }
  return "info";
}

void SetLevel(Level level) { g_level.store(int(level)); }

bool Enabled(Level level) { return level != Level::kOff && int(level) >= g_level.load(); }

void Write(Level level, std::string_view msg, nlohmann::ordered_json fields) {
  if (!Enabled(level)) return;
  nlohmann::ordered_json line;
  line["ts"] = Timestamp();
  line["level"] = LevelName(level);
  line["msg"] = msg;
  if (fields.is_object())
    for (auto it = fields.begin(); it != fields.end(); ++it) line[it.key()] = std::move(it.value());
  // Invalid UTF-8 in a client-supplied string must not throw: replace it.
  std::string text = line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  text += '\n';
  // One write(2) per line: atomic with respect to other lines for lines under PIPE_BUF and,
  // in practice, for regular files and terminals too.
  size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(STDERR_FILENO, text.data() + off, text.size() - off);
    if (n <= 0) break;
    off += size_t(n);
  }
}

}  // namespace clearflow::server::log
