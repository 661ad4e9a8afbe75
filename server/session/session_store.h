// Sessions and the objects computed in them ("sessions/{id}/objects/{id}"): geometry kept on
// the server for fetching and rendering. Memory is bounded per session and in total; idle
// sessions expire. Two sessions never see each other's objects: every lookup goes through the
// session named in the object's own name, and ids are random.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/mesh/poly_data.h"

namespace clearflow::server {

struct SessionObject {
  // sessions/{session}/objects/{ordinal}, or a derived object's
  // sessions/{session}/objects/{ordinal}/{suffix} (a reformed surface: .../objects/3/reformed)
  std::string name;
  uint64_t ordinal = 0;   // 1, 2, ... for objects; a derived object has its parent's
  uint64_t sequence = 0;  // 1, 2, ... in the order the session's objects were made (derived too)
  std::string family;     // sessions/{session}/families/{n} when made as one of a family
  std::string kind;     // "streamlines", "stream_surface", ...
  std::string dataset;  // what it was computed from
  mesh::PolyData geometry;
  size_t bytes = 0;
};

struct SessionInfo {
  std::string name;
  size_t objects = 0;
  size_t bytes = 0;
  std::chrono::seconds idle_ttl{0};
};

class SessionStore {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    size_t per_session_bytes = size_t{2} << 30;
    size_t total_bytes = size_t{8} << 30;
    size_t max_sessions = 1024;
    size_t max_objects_per_session = 10'000;
    std::chrono::seconds default_ttl{30 * 60};
    std::chrono::seconds max_ttl{24 * 3600};
  };
  explicit SessionStore(Options options) : options_(options), rng_(std::random_device{}()) {}

  // A new session; ttl 0 takes the default. InvalidArgument past max_ttl, ResourceExhausted
  // past max_sessions.
  absl::StatusOr<SessionInfo> Create(std::chrono::seconds ttl);
  absl::Status Delete(absl::string_view session);
  absl::StatusOr<SessionInfo> Get(absl::string_view session);

  // Stores geometry in the session; returns its object name. ResourceExhausted naming the
  // budget when it does not fit.
  absl::StatusOr<std::string> AddObject(absl::string_view session, std::string kind,
                                        std::string dataset, mesh::PolyData geometry,
                                        std::string family = "");
  // Stores a result derived from the object `parent` as "{parent}/{suffix}", replacing an
  // earlier result of that name (reforming a surface again updates its reformed copy): derived
  // results do not take ordinals, so the objects a user computes keep their numbers.
  // NotFound when the parent does not exist; budgets as AddObject.
  absl::StatusOr<std::string> AddDerivedObject(absl::string_view parent, absl::string_view suffix,
                                               std::string kind, std::string dataset,
                                               mesh::PolyData geometry, std::string family = "");
  // A new family name of the session ("sessions/{id}/families/{n}"), for members made together.
  absl::StatusOr<std::string> NewFamily(absl::string_view session);
  absl::StatusOr<std::shared_ptr<const SessionObject>> GetObject(absl::string_view object);
  // The session's objects in the order they were made.
  absl::StatusOr<std::vector<std::shared_ptr<const SessionObject>>> ListObjects(
      absl::string_view session);
  absl::Status DeleteObject(absl::string_view object);

  // Drops sessions idle for longer than their ttl; returns how many. Called by a timer.
  size_t ExpireIdle(Clock::time_point now = Clock::now());
  size_t TotalBytes() const;

 private:
  using ObjectMap = std::map<std::string, std::shared_ptr<const SessionObject>, std::less<>>;
  struct Session {
    std::string name;
    std::chrono::seconds ttl;
    Clock::time_point last_used;
    ObjectMap objects;
    size_t bytes = 0;
    uint64_t next_object = 1;
    uint64_t next_sequence = 1;
    uint64_t next_family = 1;
  };
  // Budget checks for `bytes` more (less `replacing` bytes freed) in session s.
  absl::Status CheckBudgetsLocked(const Session& s, size_t bytes, size_t replacing) const;
  // The live session named `session` (touching its idle timer), or NotFound.
  absl::StatusOr<Session*> FindLocked(absl::string_view session);
  // The session and map entry of an object name; InvalidArgument for a malformed name.
  absl::StatusOr<std::pair<Session*, ObjectMap::iterator>> FindObjectLocked(
      absl::string_view object);
  static SessionInfo InfoOf(const Session& s);

  Options options_;
  mutable std::mutex mutex_;
  std::map<std::string, Session, std::less<>> sessions_;
  size_t total_bytes_ = 0;
  std::mt19937_64 rng_;
};

// "sessions/S/objects/7[/...]" or "sessions/S/families/2" -> "sessions/S": the strand a call
// on that name runs on; "" for any other shape (the store's lookup then says what is wrong).
std::string_view SessionOfName(std::string_view name);

// Bytes of a PolyData's buffers, for the budgets.
size_t PolyDataBytes(const mesh::PolyData& poly);

}  // namespace clearflow::server
