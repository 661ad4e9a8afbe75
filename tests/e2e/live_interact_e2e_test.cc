// End to end: parameter changes on the Interact stream. A live object (a streamline rake
// or a stream surface the stream computes itself) is recomputed only when its recipe
// changes; style changes rebuild the scene; camera moves only re-draw. Also the CLI's
// --steps script.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "client/cpp/clearflow_client.h"
#include "tests/e2e/server_process.h"
#include "tests/e2e/session_fixture.h"
#include "tests/renderer_requirement.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class LiveInteractE2eTest : public SessionFixture<LiveInteractE2eTest> {
 public:
  static constexpr const char* kName = "live-e2e";

 protected:
  void SetUp() override {
    SessionFixture::SetUp();
    if (HasFatalFailure()) return;
    // Skip where the server has no EGL renderer (nothing can draw then).
    auto stream = client_->Interact();
    v1::InteractRequest probe = Request(1, Rake(1, 1, 1, 3), true);
    probe.set_width(16);
    probe.set_height(16);
    ASSERT_TRUE(stream->Write(probe));
    stream->WritesDone();
    v1::Frame frame;
    while (stream->Read(&frame)) {
    }
    const absl::Status s = stream->Finish();
    if (s.code() == absl::StatusCode::kUnavailable && testing::SaysNoRenderer(s.message()))
      CLEARFLOW_SKIP_WITHOUT_RENDERER(s.ToString());
    ASSERT_TRUE(s.ok()) << s;
  }

  // Streamlines in the ABC flow from `count` seeds on a rake from (x, y, z) to (x+3, y+3, z+3).
  static v1::LiveObject Rake(double x, double y, double z, uint32_t count) {
    v1::LiveObject live;
    live.set_id("rake");
    v1::ComputeStreamlinesRequest* r = live.mutable_streamlines();
    r->set_dataset("builtin/abc");
    r->mutable_params()->set_step_size(0.05);
    r->mutable_params()->set_max_steps(200);
    v1::SeedRake* rake = live.mutable_rake();
    rake->mutable_start()->set_x(x), rake->mutable_start()->set_y(y);
    rake->mutable_start()->set_z(z);
    rake->mutable_end()->set_x(x + 3), rake->mutable_end()->set_y(y + 3);
    rake->mutable_end()->set_z(z + 3);
    rake->set_count(count);
    return live;
  }

  v1::InteractRequest Request(uint64_t id, const v1::LiveObject* live, bool items,
                              double azimuth = 30, const std::string& color_map = "") {
    v1::InteractRequest r;
    r.set_request_id(id);
    r.set_session(session_);
    if (live) *r.add_live() = *live;
    if (items) {
      v1::RenderItem* item = r.add_items();
      item->set_object("live/rake");
      item->set_color_by("speed");
      item->set_color_map(color_map);
    }
    r.set_width(240);
    r.set_height(180);
    r.mutable_camera()->set_azimuth_deg(azimuth);
    r.mutable_camera()->set_elevation_deg(20);
    return r;
  }
  v1::InteractRequest Request(uint64_t id, const v1::LiveObject& live, bool items) {
    return Request(id, &live, items);
  }

  size_t ObjectCount() {
    auto list = client_->ListObjects(session_);
    EXPECT_TRUE(list.ok()) << list.status();
    return list.ok() ? size_t(list->objects_size()) : 0;
  }

};

// Writes one request and reads its frame (lock step: nothing is coalesced).
v1::Frame Step(client::InteractStream& stream, const v1::InteractRequest& request) {
  v1::Frame frame;
  EXPECT_TRUE(stream.Write(request));
  EXPECT_TRUE(stream.Read(&frame));
  EXPECT_EQ(frame.request_id(), request.request_id());
  return frame;
}

std::vector<std::string> Recomputed(const v1::Frame& f) {
  return {f.recomputed().begin(), f.recomputed().end()};
}

TEST_F(LiveInteractE2eTest, OnlyWhatChangedIsRecomputed) {
  const size_t objects_before = ObjectCount();
  auto stream = client_->Interact();
  const v1::LiveObject first = Rake(1, 1, 1, 8);
  const v1::Frame f1 = Step(*stream, Request(1, first, true));
  EXPECT_EQ(Recomputed(f1), std::vector<std::string>{"rake"});
  EXPECT_GT(f1.compute_seconds(), 0.0);
  EXPECT_EQ(ObjectCount(), objects_before + 1) << "the live object lives in the session";

  // A camera move: nothing recomputed or rebuilt, a different picture.
  const v1::Frame f2 = Step(*stream, Request(2, nullptr, false, 75));
  EXPECT_TRUE(Recomputed(f2).empty());
  EXPECT_EQ(f2.compute_seconds(), 0.0);
  EXPECT_NE(f2.png(), f1.png());

  // The same recipe sent again costs nothing: the same picture.
  const v1::Frame f3 = Step(*stream, [&] {
    v1::InteractRequest r = Request(3, &first, false, 75);
    return r;
  }());
  EXPECT_TRUE(Recomputed(f3).empty());
  EXPECT_EQ(f3.compute_seconds(), 0.0);
  EXPECT_EQ(f3.png(), f2.png());

  // The seed moves (and there are more seeds): the curves are recomputed, the picture changes.
  const v1::LiveObject moved = Rake(2, 1.5, 0.5, 20);
  const v1::Frame f4 = Step(*stream, Request(4, &moved, false, 75));
  EXPECT_EQ(Recomputed(f4), std::vector<std::string>{"rake"});
  EXPECT_GT(f4.compute_seconds(), 0.0);
  EXPECT_NE(f4.png(), f3.png());
  EXPECT_EQ(ObjectCount(), objects_before + 1) << "the old geometry is replaced, not kept";

  // A colour map change: the scene is rebuilt (compute > 0) but nothing is recomputed.
  const v1::Frame f5 = Step(*stream, Request(5, nullptr, true, 75, "Greys"));
  EXPECT_TRUE(Recomputed(f5).empty());
  EXPECT_GT(f5.compute_seconds(), 0.0);
  EXPECT_NE(f5.png(), f4.png());

  ASSERT_TRUE(stream->WritesDone());
  v1::Frame extra;
  EXPECT_FALSE(stream->Read(&extra));
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(ObjectCount(), objects_before) << "the stream's live objects go with it";
}

TEST_F(LiveInteractE2eTest, BadLiveObjectsEndTheStreamNamingTheField) {
  {
    auto stream = client_->Interact();
    v1::LiveObject bad = Rake(1, 1, 1, 4);
    bad.mutable_streamlines()->mutable_params()->set_step_size(-1);
    stream->Write(Request(1, bad, true));
    v1::Frame frame;
    EXPECT_FALSE(stream->Read(&frame));
    const absl::Status s = stream->Finish();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_NE(s.message().find("live[0]"), std::string::npos) << s;
    EXPECT_NE(s.message().find("params.step"), std::string::npos) << s;
  }
  {
    auto stream = client_->Interact();
    v1::InteractRequest r = Request(1, nullptr, true);  // draws live/rake, never defined
    stream->Write(r);
    v1::Frame frame;
    EXPECT_FALSE(stream->Read(&frame));
    const absl::Status s = stream->Finish();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_NE(s.message().find("items[0].object 'live/rake'"), std::string::npos) << s;
  }
  {
    auto stream = client_->Interact();
    v1::LiveObject bad = Rake(1, 1, 1, 200'000);
    stream->Write(Request(1, bad, true));
    v1::Frame frame;
    EXPECT_FALSE(stream->Read(&frame));
    const absl::Status s = stream->Finish();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_NE(s.message().find("rake.count"), std::string::npos) << s;
  }
  // The server still serves.
  auto stream = client_->Interact();
  Step(*stream, Request(1, Rake(1, 1, 1, 3), true));
  stream->WritesDone();
  v1::Frame frame;
  EXPECT_FALSE(stream->Read(&frame));
  EXPECT_TRUE(stream->Finish().ok());
}

// A live split shows any node of the tree, or the exploded leaves, and a change of the tree's
// parameters recomputes it; a node outside the tree ends the stream naming split_node.
TEST_F(LiveInteractE2eTest, LiveSplitShowsAnyNode) {
  v1::ComputeStreamSurfaceRequest surface;
  surface.set_session(session_);
  surface.set_dataset("builtin/abc");
  surface.mutable_seed_start()->set_x(1), surface.mutable_seed_start()->set_y(2);
  surface.mutable_seed_start()->set_z(3.14159);
  surface.mutable_seed_end()->set_x(5), surface.mutable_seed_end()->set_y(2);
  surface.mutable_seed_end()->set_z(3.14159);
  surface.set_arc_length(12);
  surface.set_omit_geometry(true);
  auto made = client_->ComputeStreamSurface(surface);
  ASSERT_TRUE(made.ok()) << made.status();
  v1::LiveObject live;
  live.set_id("tree");
  live.mutable_split()->set_object(made->object());
  live.mutable_split()->set_levels(2);
  live.set_split_node(1);
  auto request = [&](uint64_t id, bool with_live) {
    v1::InteractRequest r = Request(id, with_live ? &live : nullptr, false);
    v1::RenderItem* item = r.add_items();
    item->set_object("live/tree");
    item->set_color_by("time");
    return r;
  };
  {
    auto stream = client_->Interact();
    const v1::Frame first = Step(*stream, request(1, true));
    EXPECT_EQ(Recomputed(first), std::vector<std::string>{"tree"});
    EXPECT_FALSE(first.png().empty());
    // The same recipe costs nothing; another node or the exploded view recomputes.
    EXPECT_TRUE(Recomputed(Step(*stream, request(2, true))).empty());
    live.set_split_exploded(true);
    const v1::Frame exploded = Step(*stream, request(3, true));
    EXPECT_EQ(Recomputed(exploded), std::vector<std::string>{"tree"});
    EXPECT_NE(exploded.png(), first.png());
    stream->WritesDone();
    v1::Frame frame;
    EXPECT_FALSE(stream->Read(&frame));
    EXPECT_TRUE(stream->Finish().ok());
  }
  {
    live.set_split_exploded(false);
    live.set_split_node(99);
    auto stream = client_->Interact();
    stream->Write(request(1, true));
    v1::Frame frame;
    EXPECT_FALSE(stream->Read(&frame));
    const absl::Status s = stream->Finish();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_NE(s.message().find("split_node"), std::string::npos) << s;
  }
}

TEST_F(LiveInteractE2eTest, LiveSeedingFollowsTheCountAndShowsThePlane) {
  v1::LiveObject live;
  live.set_id("seeds");
  v1::SeedSurfacesRequest* r = live.mutable_seed_surfaces();
  r->set_dataset("builtin/converging_diverging");
  r->mutable_point()->set_x(-0.6), r->mutable_point()->set_y(0.3), r->mutable_point()->set_z(0);
  r->set_count(1);
  r->set_width(0.3);
  r->set_length(1.6);
  auto request = [&](uint64_t id) {
    v1::InteractRequest q = Request(id, &live, false);
    v1::RenderItem* item = q.add_items();
    item->set_object("live/seeds");
    item->set_color_by("surface");
    return q;
  };
  auto stream = client_->Interact();
  const v1::Frame first = Step(*stream, request(1));
  EXPECT_EQ(Recomputed(first), std::vector<std::string>{"seeds"});
  EXPECT_TRUE(Recomputed(Step(*stream, request(2))).empty()) << "the same recipe costs nothing";
  r->set_count(2);
  const v1::Frame two = Step(*stream, request(3));
  EXPECT_EQ(Recomputed(two), std::vector<std::string>{"seeds"});
  EXPECT_NE(two.png(), first.png()) << "a second surface is drawn";
  // A pick at the image centre lands on the drawn surfaces (the camera fits them): the point a
  // click in the live view makes the new point of interest.
  v1::InteractRequest picking = request(4);
  picking.clear_live();
  v1::Pixel* pixel = picking.add_pick();
  pixel->set_x(120), pixel->set_y(90);
  const v1::Frame picked = Step(*stream, picking);
  ASSERT_EQ(picked.picks_size(), 1);
  EXPECT_EQ(picked.picks(0).pixel().x(), 120u);
  if (picked.picks(0).hit()) {
    const v1::Vec3& p = picked.picks(0).point();
    EXPECT_LT(std::abs(p.x()), 1.0);
    EXPECT_LT(std::hypot(p.y(), p.z()), 1.0);
  }
  live.set_seeding_plane(true);
  const v1::Frame plane = Step(*stream, request(5));
  EXPECT_NE(plane.png(), two.png()) << "the plane instead of the surfaces";
  stream->WritesDone();
  v1::Frame frame;
  EXPECT_FALSE(stream->Read(&frame));
  EXPECT_TRUE(stream->Finish().ok());
  // That a count change reuses the streamlines, matrix, MDS and tensor is
  // SeedSurfaces.TheCacheAnswersACountChange (the live object keeps one SeedingCache).
}

TEST_F(LiveInteractE2eTest, CliStepsScriptChangesParameters) {
  const std::string steps = (dir_ / "steps.txt").string();
  std::ofstream(steps) << "# a stream surface in the ABC flow; a camera move; a moved seed\n"
                          "kind=stream-surface dataset=builtin/abc seed-line=1,1,1:2,2,1 "
                          "seed-points=20 length=2 step=0.1 color-by=speed\n"
                          "azimuth=60\n"
                          "seed=2,2,2 color-map=Greys\n";
  const std::string out = (dir_ / "steps").string();
  const CommandResult r = RunCommand(
      {BinaryPath("clearflow"), "--server", server_->address(), "--json", "interactive",
       "--session", session_, "--steps", steps, "--width", "200", "--height", "150",
       "--out-dir", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("requests").get<int>(), 3);
  EXPECT_EQ(j.at("last_request_id").get<int>(), 3);
  EXPECT_EQ(j.at("frames").get<int>() + j.at("dropped").get<int>(), 3);
  int recomputed = 0;
  for (const json& f : j.at("per_frame")) {
    if (!f.at("recomputed").empty()) {
      ++recomputed;
      EXPECT_EQ(f.at("recomputed")[0].get<std::string>(), "live");
      EXPECT_GT(f.at("compute_seconds").get<double>(), 0.0);
    }
  }
  EXPECT_GE(recomputed, 1);
  // The frame answering the moved seed (request 3) recomputed it, coalesced or not.
  EXPECT_FALSE(j.at("per_frame").back().at("recomputed").empty());

  // A bad key names the line and the key.
  std::ofstream(steps) << "azimuth=10\nwobble=3\n";
  const CommandResult bad =
      RunCommand({BinaryPath("clearflow"), "--server", server_->address(), "interactive",
                  "--session", session_, "--item", "live/x", "--steps", steps});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find(":2: unknown key 'wobble'"), std::string::npos) << bad.err;
}

// Live streamlines drawn as ribbons (the CLI then also samples their vorticity, so that they spin
// with the flow): the stream serves frames.
// Live glyphs: a new threshold recomputes the glyph set (the derived fields stay cached).
TEST_F(LiveInteractE2eTest, CliLiveGlyphsFollowTheThreshold) {
  const std::string steps = (dir_ / "glyph_steps.txt").string();
  std::ofstream(steps) << "kind=glyphs dataset=builtin/abc preset=box threshold=0.8 stride=8\n"
                          "azimuth=60\n"
                          "threshold=0.97\n";
  const CommandResult r = RunCommand(
      {BinaryPath("clearflow"), "--server", server_->address(), "--json", "interactive",
       "--session", session_, "--steps", steps, "--width", "200", "--height", "150",
       "--out-dir", (dir_ / "glyph_frames").string()});
  if (r.exit_code != 0 && SaysNoRenderer(r.err)) CLEARFLOW_SKIP_WITHOUT_RENDERER(r.err);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("requests").get<int>(), 3);
  int recomputed = 0;
  for (const json& f : j.at("per_frame")) {
    if (!f.at("recomputed").empty()) {
      ++recomputed;
      EXPECT_EQ(f.at("recomputed")[0].get<std::string>(), "live");
    }
  }
  EXPECT_GE(recomputed, 1);
  // The frame answering the new threshold (request 3) recomputed the set, coalesced or not.
  const json& last = j.at("per_frame").back();
  EXPECT_EQ(last.at("request_id").get<int>(), 3);
  EXPECT_EQ(last.at("recomputed"), json::array({"live"})) << last.dump();
  // A bad threshold ends the stream naming the field.
  std::ofstream(steps) << "kind=glyphs dataset=builtin/abc threshold=2\n";
  const CommandResult bad = RunCommand({BinaryPath("clearflow"), "--server", server_->address(),
                                        "interactive", "--session", session_, "--steps", steps});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("glyphs.threshold"), std::string::npos) << bad.err;
}

TEST_F(LiveInteractE2eTest, CliRibbonsOfLiveStreamlines) {
  const std::string steps = (dir_ / "ribbon_steps.txt").string();
  std::ofstream(steps) << "kind=streamlines dataset=builtin/abc rake=1,1,1:3,3,1 count=6 step=0.05 "
                          "max-steps=200 color-by=speed\n"
                          "azimuth=40\n";
  const std::string out = (dir_ / "ribbons").string();
  const CommandResult r = RunCommand({BinaryPath("clearflow"), "--server", server_->address(), "--json",
                                      "interactive", "--session", session_, "--steps", steps, "--ribbons",
                                      "--width", "160", "--height", "120", "--out-dir", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_GE(j.at("frames").get<int>(), 1);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "frame_0001.png"));
}

}  // namespace
}  // namespace clearflow::testing
