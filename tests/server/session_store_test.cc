// SessionStore: sessions are made, found, deleted and expired by their ttl (ExpireIdle takes
// the time, so no test waits); objects are kept, listed and deleted per session, and never
// found through another session; the budgets (bytes per session, bytes of all sessions,
// objects per session, sessions) refuse with RESOURCE_EXHAUSTED naming the server flag, and
// deleting or expiring gives the bytes back.
#include "server/session/session_store.h"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>

namespace clearflow::server {
namespace {

using namespace std::chrono_literals;
using Clock = SessionStore::Clock;

void ExpectError(const absl::Status& s, absl::StatusCode code,
                 std::initializer_list<const char*> parts) {
  EXPECT_EQ(s.code(), code) << s;
  for (const char* part : parts)
    EXPECT_NE(s.message().find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

// A polyline of `n` points with one scalar per point: 12 n + 8 (n + 2) + 4 n bytes.
mesh::PolyData Line(int n) {
  mesh::PolyData g;
  std::vector<int64_t> ids;
  for (int i = 0; i < n; ++i) {
    g.points.emplace_back(float(i), 0.0f, 0.0f);
    ids.push_back(i);
  }
  g.AddLine(ids);
  mesh::DataArray& speed = g.PointArray("speed", 1);
  for (int i = 0; i < n; ++i) speed.values[size_t(i)] = float(i);
  return g;
}
size_t LineBytes(int n) { return 12 * size_t(n) + 8 * size_t(n + 2) + 4 * size_t(n); }

SessionStore::Options Small() {
  SessionStore::Options o;
  o.per_session_bytes = 9'000;
  o.total_bytes = 12'000;
  o.max_sessions = 3;
  o.max_objects_per_session = 4;
  o.default_ttl = 60s;
  o.max_ttl = 3600s;
  return o;
}

TEST(SessionStoreTest, PolyDataBytesCountsEveryBuffer) {
  EXPECT_EQ(PolyDataBytes(Line(10)), LineBytes(10));
  mesh::PolyData tri;
  tri.points.resize(3);
  tri.triangles.push_back({0, 1, 2});
  tri.cell_data.push_back({"area", 1, {0.5f}});
  // 3 points, the one line offset {0}, one triangle of 3 int64, one float of cell data.
  EXPECT_EQ(PolyDataBytes(tri), 3 * 12 + 8 + 24 + 4u);
}

TEST(SessionStoreTest, CreateGetDelete) {
  SessionStore store(Small());
  auto a = store.Create(0s);
  auto b = store.Create(90s);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->name.rfind("sessions/", 0), 0u) << a->name;
  EXPECT_EQ(a->name.size(), std::string("sessions/").size() + 32) << "128 random bits in hex";
  EXPECT_NE(a->name, b->name);
  EXPECT_EQ(a->idle_ttl, 60s) << "ttl 0 = the default";
  EXPECT_EQ(b->idle_ttl, 90s);
  auto got = store.Get(a->name);
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(got->name, a->name);
  EXPECT_EQ(got->objects, 0u);
  EXPECT_EQ(got->bytes, 0u);

  ASSERT_TRUE(store.Delete(a->name).ok());
  ExpectError(store.Get(a->name).status(), absl::StatusCode::kNotFound, {a->name.c_str()});
  ExpectError(store.Delete(a->name), absl::StatusCode::kNotFound, {"not found"});
  EXPECT_TRUE(store.Get(b->name).ok()) << "the other session is untouched";
  ExpectError(store.Get("sessions/nope").status(), absl::StatusCode::kNotFound,
              {"'sessions/nope' not found"});
}

TEST(SessionStoreTest, TtlOutsideTheRangeNamesTheFieldAndTheLimit) {
  SessionStore store(Small());
  ExpectError(store.Create(3601s).status(), absl::StatusCode::kInvalidArgument,
              {"ttl_seconds must be in [0, 3600], got 3601"});
  ExpectError(store.Create(-1s).status(), absl::StatusCode::kInvalidArgument,
              {"ttl_seconds", "got -1"});
  EXPECT_TRUE(store.Create(3600s).ok()) << "the limit itself is allowed";
}

TEST(SessionStoreTest, IdleSessionsExpireByTheirOwnTtl) {
  SessionStore store(Small());
  const Clock::time_point before = Clock::now();
  auto short_lived = store.Create(10s);
  auto long_lived = store.Create(100s);
  ASSERT_TRUE(short_lived.ok() && long_lived.ok());
  ASSERT_TRUE(store.AddObject(short_lived->name, "streamlines", "builtin/abc", Line(50)).ok());
  EXPECT_EQ(store.TotalBytes(), LineBytes(50));

  EXPECT_EQ(store.ExpireIdle(before + 5s), 0u) << "nothing idle for longer than its ttl yet";
  EXPECT_TRUE(store.Get(short_lived->name).ok());
  // Get touched the session; a minute after that it is past its 10 s, not past 100 s.
  const Clock::time_point later = Clock::now() + 60s;
  EXPECT_EQ(store.ExpireIdle(later), 1u);
  ExpectError(store.Get(short_lived->name).status(), absl::StatusCode::kNotFound,
              {"may have expired"});
  EXPECT_EQ(store.TotalBytes(), 0u) << "an expired session's objects give their bytes back";
  EXPECT_TRUE(store.Get(long_lived->name).ok());
  EXPECT_EQ(store.ExpireIdle(Clock::now() + 101s), 1u);
  EXPECT_FALSE(store.Get(long_lived->name).ok());
}

TEST(SessionStoreTest, MaxSessionsNamesTheFlag) {
  SessionStore store(Small());
  std::vector<std::string> names;
  for (int i = 0; i < 3; ++i) names.push_back(store.Create(0s)->name);
  ExpectError(store.Create(0s).status(), absl::StatusCode::kResourceExhausted,
              {"maximum of 3 sessions", "--max-sessions"});
  ASSERT_TRUE(store.Delete(names[1]).ok());
  EXPECT_TRUE(store.Create(0s).ok()) << "a deleted session frees its place";
}

TEST(SessionStoreTest, ObjectsAreKeptListedAndDeleted) {
  SessionStore store(Small());
  const std::string s = store.Create(0s)->name;
  auto first = store.AddObject(s, "streamlines", "builtin/abc", Line(20));
  auto second = store.AddObject(s, "stream_surface", "builtin/saddle", Line(30));
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(*first, s + "/objects/1");
  EXPECT_EQ(*second, s + "/objects/2");

  auto object = store.GetObject(*first);
  ASSERT_TRUE(object.ok()) << object.status();
  EXPECT_EQ((*object)->name, *first);
  EXPECT_EQ((*object)->kind, "streamlines");
  EXPECT_EQ((*object)->dataset, "builtin/abc");
  EXPECT_EQ((*object)->geometry.NumPoints(), 20);
  EXPECT_EQ((*object)->bytes, LineBytes(20));
  auto info = store.Get(s);
  EXPECT_EQ(info->objects, 2u);
  EXPECT_EQ(info->bytes, LineBytes(20) + LineBytes(30));

  auto list = store.ListObjects(s);
  ASSERT_TRUE(list.ok());
  std::set<std::string> listed;
  for (const auto& o : *list) listed.insert(o->name);
  EXPECT_EQ(listed, (std::set<std::string>{*first, *second}));

  ASSERT_TRUE(store.DeleteObject(*first).ok());
  ExpectError(store.GetObject(*first).status(), absl::StatusCode::kNotFound, {"not found"});
  EXPECT_EQ(store.Get(s)->bytes, LineBytes(30));
  EXPECT_EQ(store.TotalBytes(), LineBytes(30));
  // A reader that still holds the object keeps it alive after the delete.
  EXPECT_EQ((*object)->geometry.NumPoints(), 20);
  // Object ids are never reused.
  EXPECT_EQ(*store.AddObject(s, "streamlines", "builtin/abc", Line(5)), s + "/objects/3");

  ASSERT_TRUE(store.Delete(s).ok());
  EXPECT_EQ(store.TotalBytes(), 0u) << "deleting the session gives its objects' bytes back";
}

TEST(SessionStoreTest, ObjectNamesAreCheckedAndSessionsStayApart) {
  SessionStore store(Small());
  const std::string a = store.Create(0s)->name, b = store.Create(0s)->name;
  const std::string in_a = *store.AddObject(a, "streamlines", "builtin/abc", Line(4));
  for (const char* bad : {"objects/1", "sessions/x", "sessions/x/objects/", "foo"})
    ExpectError(store.GetObject(bad).status(), absl::StatusCode::kInvalidArgument,
                {"must look like sessions/{session}/objects/{object}"});
  // a's object id under b's name is b's (nonexistent) object, not a's.
  ExpectError(store.GetObject(b + "/objects/1").status(), absl::StatusCode::kNotFound,
              {"not found"});
  ExpectError(store.DeleteObject(b + "/objects/1"), absl::StatusCode::kNotFound, {"not found"});
  EXPECT_TRUE(store.GetObject(in_a).ok()) << "and a's object is still there";
  auto listed = store.ListObjects(b);
  ASSERT_TRUE(listed.ok());
  EXPECT_TRUE(listed->empty());
  ExpectError(store.AddObject("sessions/none", "streamlines", "", Line(4)).status(),
              absl::StatusCode::kNotFound, {"sessions/none"});
}

TEST(SessionStoreTest, PerSessionBudgetNamesTheFlag) {
  SessionStore store(Small());  // 9,000 bytes per session; a Line(200) is 4,816
  const std::string s = store.Create(0s)->name;
  ASSERT_EQ(LineBytes(200), 4816u);
  auto kept = store.AddObject(s, "streamlines", "", Line(200));
  ASSERT_TRUE(kept.ok());
  ExpectError(store.AddObject(s, "streamlines", "", Line(200)).status(),
              absl::StatusCode::kResourceExhausted,
              {"4816 bytes", "session budget of 9000 bytes", "--session-mb", "4816 in use"});
  EXPECT_EQ(store.Get(s)->objects, 1u) << "a refused object is not kept";
  ASSERT_TRUE(store.DeleteObject(*kept).ok());
  EXPECT_TRUE(store.AddObject(s, "streamlines", "", Line(200)).ok()) << "it fits after a delete";
}

TEST(SessionStoreTest, TotalBudgetNamesTheFlag) {
  SessionStore store(Small());  // 12,000 bytes in all: 4,816 in each of two sessions fit,
                                // 2,416 more do not (though b's own budget would take them)
  const std::string a = store.Create(0s)->name, b = store.Create(0s)->name;
  ASSERT_TRUE(store.AddObject(a, "streamlines", "", Line(200)).ok());
  ASSERT_TRUE(store.AddObject(b, "streamlines", "", Line(200)).ok());
  ExpectError(store.AddObject(b, "streamlines", "", Line(100)).status(),
              absl::StatusCode::kResourceExhausted,
              {"budget of all sessions together of 12000 bytes", "--sessions-mb", "9632 in use"});
  ASSERT_EQ(LineBytes(100), 2416u);
  EXPECT_EQ(store.TotalBytes(), 2 * LineBytes(200));
  ASSERT_TRUE(store.Delete(a).ok());
  EXPECT_TRUE(store.AddObject(b, "streamlines", "", Line(100)).ok());
}

TEST(SessionStoreTest, ObjectCountPerSessionIsBounded) {
  SessionStore store(Small());  // 4 objects per session
  const std::string s = store.Create(0s)->name;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(store.AddObject(s, "streamlines", "", Line(2)).ok());
  ExpectError(store.AddObject(s, "streamlines", "", Line(2)).status(),
              absl::StatusCode::kResourceExhausted, {"maximum of 4 objects"});
}

// Results derived from an object ("{object}/reformed") take no ordinal, replace an earlier
// result of their name with its bytes given back, list after the objects made before them, and
// need their parent; families are numbered per session and carried by their members.
TEST(SessionStoreTest, DerivedObjectsKeepTheOrdinalsAndReplaceThemselves) {
  SessionStore store(Small());
  const std::string s = store.Create(0s)->name;
  auto family = store.NewFamily(s);
  ASSERT_TRUE(family.ok());
  EXPECT_EQ(*family, s + "/families/1");
  EXPECT_EQ(*store.NewFamily(s), s + "/families/2");
  const std::string first = *store.AddObject(s, "time_surface", "gyre", Line(10), *family);
  auto derived = store.AddDerivedObject(first, "reformed", "reformed_surface", "gyre", Line(20),
                                        *family);
  ASSERT_TRUE(derived.ok()) << derived.status();
  EXPECT_EQ(*derived, first + "/reformed");
  EXPECT_EQ(*store.AddObject(s, "time_surface", "gyre", Line(10)), s + "/objects/2");
  EXPECT_EQ(store.Get(s)->bytes, 2 * LineBytes(10) + LineBytes(20));

  // Again: replaced, not added; the session's bytes follow the new size.
  ASSERT_TRUE(store.AddDerivedObject(first, "reformed", "reformed_surface", "gyre", Line(5)).ok());
  EXPECT_EQ(store.Get(s)->objects, 3u);
  EXPECT_EQ(store.Get(s)->bytes, 2 * LineBytes(10) + LineBytes(5));
  EXPECT_EQ(store.TotalBytes(), 2 * LineBytes(10) + LineBytes(5));
  EXPECT_EQ((*store.GetObject(first + "/reformed"))->geometry.NumPoints(), 5);

  // Listed in the order made: the replaced result is the newest.
  auto list = store.ListObjects(s);
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 3u);
  EXPECT_EQ((*list)[0]->name, first);
  EXPECT_EQ((*list)[0]->family, *family);
  EXPECT_EQ((*list)[1]->name, s + "/objects/2");
  EXPECT_EQ((*list)[2]->name, first + "/reformed");
  EXPECT_EQ((*list)[2]->ordinal, (*list)[0]->ordinal);

  // Every name shape resolves to its session's strand.
  EXPECT_EQ(SessionOfName(first + "/reformed"), s);
  EXPECT_EQ(SessionOfName(*family), s);
  EXPECT_EQ(SessionOfName("sessions/x"), "");
  ExpectError(store.AddDerivedObject(s + "/objects/9", "reformed", "", "", Line(2)).status(),
              absl::StatusCode::kNotFound, {"not found"});
  // The budget counts a replacement's net growth: 9,000 bytes per session.
  ExpectError(store.AddDerivedObject(first, "reformed", "", "", Line(400)).status(),
              absl::StatusCode::kResourceExhausted, {"--session-mb"});
  EXPECT_EQ((*store.GetObject(first + "/reformed"))->geometry.NumPoints(), 5) << "kept on refusal";
}

}  // namespace
}  // namespace clearflow::server
