#include "server/session/session_store.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"

namespace clearflow::server {
namespace {

constexpr absl::string_view kSessionsPrefix = "sessions/";
constexpr absl::string_view kObjectsInfix = "/objects/";

// "sessions/abc/objects/7" -> "sessions/abc"; empty when the name has the wrong shape.
std::string SessionOfObject(absl::string_view object) {
  const size_t at = object.find(kObjectsInfix);
  if (!absl::StartsWith(object, kSessionsPrefix) || at == absl::string_view::npos ||
      at + kObjectsInfix.size() >= object.size())
    return "";
  return std::string(object.substr(0, at));
}

}  // namespace

std::string_view SessionOfName(std::string_view name) {
  for (std::string_view infix : {"/objects/", "/families/"})
    if (const size_t at = name.find(infix); at != std::string_view::npos) return name.substr(0, at);
  return {};
}

size_t PolyDataBytes(const mesh::PolyData& poly) {
  size_t bytes = poly.points.size() * sizeof(math::Vec3f) +
                 (poly.line_offsets.size() + poly.line_connectivity.size()) * sizeof(int64_t) +
                 poly.triangles.size() * sizeof(poly.triangles[0]);
  for (const auto& a : poly.point_data) bytes += a.values.size() * sizeof(float);
  for (const auto& a : poly.cell_data) bytes += a.values.size() * sizeof(float);
  return bytes;
}

SessionInfo SessionStore::InfoOf(const Session& s) {
  return {s.name, s.objects.size(), s.bytes, s.ttl};
}

absl::StatusOr<SessionInfo> SessionStore::Create(std::chrono::seconds ttl) {
  if (ttl.count() < 0 || ttl > options_.max_ttl)
    return status::InvalidField(
        "ttl_seconds",
        absl::StrCat("must be in [0, ", options_.max_ttl.count(), "], got ", ttl.count()));
  if (ttl.count() == 0) ttl = options_.default_ttl;
  std::lock_guard<std::mutex> lock(mutex_);
  if (sessions_.size() >= options_.max_sessions)
    return status::QuotaExceeded(
        "--max-sessions",
        absl::StrCat("the server holds the maximum of ", options_.max_sessions,
                     " sessions (--max-sessions); delete one or wait for idle ones to expire"));
  char id[33];
  std::snprintf(id, sizeof id, "%016" PRIx64 "%016" PRIx64, rng_(), rng_());
  Session s;
  s.name = absl::StrCat(kSessionsPrefix, id);
  s.ttl = ttl;
  s.last_used = Clock::now();
  const SessionInfo info = InfoOf(s);
  sessions_.emplace(s.name, std::move(s));
  return info;
}

absl::StatusOr<SessionStore::Session*> SessionStore::FindLocked(absl::string_view session) {
  auto it = sessions_.find(session);
  if (it == sessions_.end())
    return absl::NotFoundError(absl::StrCat("session '", session,
                                            "' not found (it may have expired)"));
  it->second.last_used = Clock::now();
  return &it->second;
}

absl::Status SessionStore::Delete(absl::string_view session) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sessions_.find(session);
  if (it == sessions_.end())
    return absl::NotFoundError(absl::StrCat("session '", session, "' not found"));
  total_bytes_ -= it->second.bytes;
  sessions_.erase(it);
  return absl::OkStatus();
}

absl::StatusOr<SessionInfo> SessionStore::Get(absl::string_view session) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto s = FindLocked(session);
  if (!s.ok()) return s.status();
  return InfoOf(**s);
}

absl::Status SessionStore::CheckBudgetsLocked(const Session& s, size_t bytes,
                                              size_t replacing) const {
  if (s.bytes - replacing + bytes > options_.per_session_bytes)
    return status::QuotaExceeded(
        "--session-mb",
        absl::StrCat("object of ", bytes, " bytes does not fit the session budget of ",
                     options_.per_session_bytes, " bytes (--session-mb; ", s.bytes,
                     " in use); delete objects first"));
  if (total_bytes_ - replacing + bytes > options_.total_bytes)
    return status::QuotaExceeded(
        "--sessions-mb",
        absl::StrCat("object of ", bytes,
                     " bytes does not fit the budget of all sessions together of ",
                     options_.total_bytes, " bytes (--sessions-mb; ", total_bytes_, " in use)"));
  return absl::OkStatus();
}

absl::StatusOr<std::string> SessionStore::AddObject(absl::string_view session, std::string kind,
                                                    std::string dataset,
                                                    mesh::PolyData geometry, std::string family) {
  const size_t bytes = PolyDataBytes(geometry);
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = FindLocked(session);
  if (!found.ok()) return found.status();
  Session& s = **found;
  if (s.objects.size() >= options_.max_objects_per_session)
    return status::QuotaExceeded("objects per session",
                                 absl::StrCat("session holds the maximum of ",
                                              options_.max_objects_per_session, " objects"));
  if (absl::Status b = CheckBudgetsLocked(s, bytes, 0); !b.ok()) return b;
  auto object = std::make_shared<SessionObject>();
  object->ordinal = s.next_object++;
  object->sequence = s.next_sequence++;
  object->name = absl::StrCat(s.name, kObjectsInfix, object->ordinal);
  object->kind = std::move(kind);
  object->dataset = std::move(dataset);
  object->family = std::move(family);
  object->geometry = std::move(geometry);
  object->bytes = bytes;
  s.bytes += bytes;
  total_bytes_ += bytes;
  std::string name = object->name;
  s.objects.emplace(name, std::move(object));
  return name;
}

absl::StatusOr<std::string> SessionStore::AddDerivedObject(absl::string_view parent,
                                                           absl::string_view suffix,
                                                           std::string kind, std::string dataset,
                                                           mesh::PolyData geometry,
                                                           std::string family) {
  const size_t bytes = PolyDataBytes(geometry);
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = FindObjectLocked(parent);
  if (!found.ok()) return found.status();
  Session& s = *found->first;
  const std::string name = absl::StrCat(parent, "/", suffix);
  auto existing = s.objects.find(name);
  const size_t replacing = existing == s.objects.end() ? 0 : existing->second->bytes;
  if (existing == s.objects.end() && s.objects.size() >= options_.max_objects_per_session)
    return status::QuotaExceeded("objects per session",
                                 absl::StrCat("session holds the maximum of ",
                                              options_.max_objects_per_session, " objects"));
  if (absl::Status b = CheckBudgetsLocked(s, bytes, replacing); !b.ok()) return b;
  auto object = std::make_shared<SessionObject>();
  object->ordinal = found->second->second->ordinal;
  object->sequence = s.next_sequence++;
  object->name = name;
  object->kind = std::move(kind);
  object->dataset = std::move(dataset);
  object->family = std::move(family);
  object->geometry = std::move(geometry);
  object->bytes = bytes;
  s.bytes = s.bytes - replacing + bytes;  // replacing <= s.bytes: it is counted there
  total_bytes_ = total_bytes_ - replacing + bytes;
  s.objects[name] = std::move(object);
  return name;
}

absl::StatusOr<std::string> SessionStore::NewFamily(absl::string_view session) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = FindLocked(session);
  if (!found.ok()) return found.status();
  return absl::StrCat((*found)->name, "/families/", (*found)->next_family++);
}

absl::StatusOr<std::pair<SessionStore::Session*, SessionStore::ObjectMap::iterator>>
SessionStore::FindObjectLocked(absl::string_view object) {
  const std::string session = SessionOfObject(object);
  if (session.empty())
    return status::InvalidField(
        "name", "must look like sessions/{session}/objects/{object}",
        absl::StrCat("object name '", object,
                     "' must look like sessions/{session}/objects/{object}"));
  auto s = FindLocked(session);
  if (!s.ok()) return s.status();
  auto it = (*s)->objects.find(object);
  if (it == (*s)->objects.end())
    return absl::NotFoundError(absl::StrCat("object '", object, "' not found"));
  return std::make_pair(*s, it);
}

absl::StatusOr<std::shared_ptr<const SessionObject>> SessionStore::GetObject(
    absl::string_view object) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = FindObjectLocked(object);
  if (!found.ok()) return found.status();
  return found->second->second;
}

absl::StatusOr<std::vector<std::shared_ptr<const SessionObject>>> SessionStore::ListObjects(
    absl::string_view session) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto s = FindLocked(session);
  if (!s.ok()) return s.status();
  std::vector<std::shared_ptr<const SessionObject>> out;
  for (const auto& [name, object] : (*s)->objects) out.push_back(object);
  // The map orders names as strings ("objects/10" before "objects/2"); clients page in the
  // order the objects were made (a derived object after the objects made before it).
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a->sequence < b->sequence; });
  return out;
}

absl::Status SessionStore::DeleteObject(absl::string_view object) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = FindObjectLocked(object);
  if (!found.ok()) return found.status();
  auto [session, it] = *found;
  session->bytes -= it->second->bytes;
  total_bytes_ -= it->second->bytes;
  session->objects.erase(it);
  return absl::OkStatus();
}

size_t SessionStore::ExpireIdle(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t expired = 0;
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    if (now - it->second.last_used > it->second.ttl) {
      total_bytes_ -= it->second.bytes;
      it = sessions_.erase(it);
      ++expired;
    } else {
      ++it;
    }
  }
  return expired;
}

size_t SessionStore::TotalBytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_bytes_;
}

}  // namespace clearflow::server
