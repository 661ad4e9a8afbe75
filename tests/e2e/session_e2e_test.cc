// End to end: sessions keep objects on the server; two sessions never see each other's
// objects; Render turns objects into a PNG; bad render requests name the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "client/cpp/clearflow_client.h"
#include "common/status/field_violation.h"
#include "server/render/image.h"
#include "tests/e2e/cli_suite.h"
#include "tests/renderer_requirement.h"

namespace clearflow::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class SessionE2eTest : public CliSuite {
 protected:
  static void SetUpTestSuite() {
    StartServer({});
    std::ofstream(dir_ / "seeds.csv") << "0.1,0.2,0.3\n-0.5,0.5,0.0\n0.0,-0.3,0.6\n";
  }
  static std::string Streamlines(const std::string& session) {
    return CliJson({"streamlines", "builtin/saddle", "--seeds", (dir_ / "seeds.csv").string(),
                    "--step", "0.05", "--session", session})
        .at("object");
  }
};

TEST_F(SessionE2eTest, ObjectsAreListedFetchedAndDeleted) {
  const std::string s = NewSession();
  const std::string object = Streamlines(s);
  EXPECT_EQ(object.rfind(s + "/objects/", 0), 0u) << object;
  const json list = CliJson({"objects", s});
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].at("kind"), "streamlines");
  EXPECT_EQ(list[0].at("lines").get<int>(), 3);
  const json fetched = CliJson({"fetch", object, "--out", Path("fetched.vtp")});
  EXPECT_GT(fetched.at("bytes").get<size_t>(), 100u);
  EXPECT_EQ(fs::file_size(Path("fetched.vtp")), fetched.at("bytes").get<size_t>());
  CliJson({"delete-object", object});
  EXPECT_EQ(CliJson({"objects", s}).size(), 0u);
  const CommandResult gone = Cli({"fetch", object, "--out", Path("gone.vtp")});
  EXPECT_EQ(gone.exit_code, 3) << gone.err;
  CliJson({"session-delete", s});
  EXPECT_EQ(Cli({"objects", s}).exit_code, 3);
}

TEST_F(SessionE2eTest, TwoSessionsDoNotSeeEachOthersObjects) {
  const std::string a = NewSession(), b = NewSession();
  ASSERT_NE(a, b);
  const std::string in_a = Streamlines(a);
  Streamlines(b);
  Streamlines(b);
  EXPECT_EQ(CliJson({"objects", a}).size(), 1u);
  EXPECT_EQ(CliJson({"objects", b}).size(), 2u);
  // Naming a's object while rendering in b is refused.
  const CommandResult r =
      Cli({"render", "--session", b, "--item", in_a, "--width", "64", "--height", "64", "--out",
           Path("cross.png")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not in session"), std::string::npos) << r.err;
  EXPECT_EQ(CliErrorField({"render", "--session", b, "--item", in_a, "--width", "64", "--height",
                           "64", "--out", Path("cross.png")}),
            "items[0].object");
}

TEST_F(SessionE2eTest, RenderWritesPngShowingTheObject) {
  const std::string s = NewSession();
  const std::string lines = Streamlines(s);
  const json surface = CliJson({"stream-surface", "builtin/saddle", "--seed-line",
                                "-0.5,0.1,0:0.5,0.1,0", "--length", "1.0", "--session", s});
  const CommandResult r =
      Cli({"--json", "render", "--session", s, "--item", lines + ":speed:YlOrRd", "--item",
           surface.at("object").get<std::string>() + ":time:Blues:0.6", "--legend", "--width",
           "320", "--height", "240", "--pick", "160,120", "--out", Path("scene.png")});
  if (r.exit_code == 1 && testing::SaysNoRenderer(r.err)) CLEARFLOW_SKIP_WITHOUT_RENDERER(r.err);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("width"), 320);
  EXPECT_FALSE(out.at("gl_renderer").get<std::string>().empty());
  std::ifstream in(Path("scene.png"), std::ios::binary);
  std::vector<std::uint8_t> png((std::istreambuf_iterator<char>(in)), {});
  auto image = render::DecodePng(png);
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_EQ(image->width, 320);
  ASSERT_EQ(image->height, 240);
  // The background is a light grey gradient; the objects are saturated colours.
  int saturated = 0;
  for (int y = 0; y < image->height; ++y)
    for (int x = 0; x < image->width; ++x) {
      const std::uint8_t* p = image->Pixel(x, y);
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi - lo > 60) ++saturated;
    }
  EXPECT_GT(saturated, 320 * 240 / 50) << "the objects should cover a visible part of the image";
  ASSERT_EQ(out.at("picks").size(), 1u);
}

// Stream ribbons: streamlines of the ABC flow sampled with their vorticity render as bands
// (wider than the default tubes, so more of the image is covered); `--ribbons` and `--lines` exclude
// each other.
TEST_F(SessionE2eTest, RibbonsDrawStreamlinesAsBands) {
  const std::string s = NewSession();
  const std::string lines =
      CliJson({"streamlines", "builtin/abc", "--seeds", (dir_ / "seeds.csv").string(), "--step", "0.05",
               "--max-steps", "200", "--attribute", "vorticity", "--session", s})
          .at("object");
  auto covered = [&](const std::string& png_path) {
    std::ifstream in(png_path, std::ios::binary);
    std::vector<std::uint8_t> png((std::istreambuf_iterator<char>(in)), {});
    auto image = render::DecodePng(png);
    EXPECT_TRUE(image.ok()) << image.status();
    int n = 0;
    if (!image.ok()) return n;
    for (int y = 0; y < image->height; ++y)
      for (int x = 0; x < image->width; ++x) {
        const std::uint8_t* p = image->Pixel(x, y);
        n += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60;
      }
    return n;
  };
  CommandResult r = Cli({"render", "--session", s, "--item", lines + ":speed:YlOrRd", "--ribbons", "--width", "320",
                         "--height", "240", "--out", Path("ribbons.png")});
  if (r.exit_code == 1 && testing::SaysNoRenderer(r.err)) CLEARFLOW_SKIP_WITHOUT_RENDERER(r.err);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Cli({"render", "--session", s, "--item", lines + ":speed:YlOrRd", "--width", "320", "--height", "240", "--out",
           Path("tubes.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(covered(Path("ribbons.png")), 2 * covered(Path("tubes.png")));
  r = Cli({"render", "--session", s, "--item", lines, "--ribbons", "--lines", "--out", Path("x.png")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
}

TEST_F(SessionE2eTest, BadRenderRequestsNameTheField) {
  const std::string s = NewSession();
  const std::string lines = Streamlines(s);
  CommandResult r = Cli({"render", "--session", s, "--item", lines, "--width", "100000", "--out",
                         Path("big.png")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("8192"), std::string::npos) << r.err;
  EXPECT_EQ(CliErrorField({"render", "--session", s, "--item", lines, "--width", "100000", "--out",
                           Path("big.png")}),
            "width");
  EXPECT_EQ(
      CliErrorField({"render", "--session", s, "--item", lines + ":nope", "--out", Path("x.png")}),
      "items[0].color_by");
  EXPECT_EQ(CliErrorField({"render", "--session", s, "--item", lines, "--item",
                           lines + ":speed:Blues:1.5", "--out", Path("x.png")}),
            "items[1].opacity");
  r = Cli({"render", "--session", s, "--item", lines + ":speed:Rainbow", "--out", Path("x.png")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("YlGnBu"), std::string::npos) << "lists known maps: " << r.err;
  EXPECT_EQ(CliErrorField({"render", "--session", s, "--item", lines + ":speed:Rainbow", "--out",
                           Path("x.png")}),
            "items[0].color_map");
  r = Cli({"render", "--session", s, "--item", s + "/objects/999", "--out", Path("x.png")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
}


// The server-wide limits: --max-sessions, and --sessions-mb across sessions besides --session-mb
// per session; each refusal is RESOURCE_EXHAUSTED naming its flag, and freeing makes room again.
class SessionLimitsE2eTest : public CliSuite {
 protected:
  static void SetUpTestSuite() {
    StartServer({"--max-sessions", "2", "--session-mb", "1", "--sessions-mb", "1"});
  }
};

TEST_F(SessionLimitsE2eTest, SessionCountAndMemoryBudgetsNameTheirFlags) {
  client::ClearFlowClient c(server_->address(), std::chrono::seconds(60));
  auto a = c.CreateSession(0);
  auto b = c.CreateSession(0);
  ASSERT_TRUE(a.ok() && b.ok());
  auto third = c.CreateSession(0);
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(third.status().message().find("--max-sessions"), std::string::npos) << third.status();
  ASSERT_EQ(status::QuotaViolationsOf(third.status()).size(), 1u) << third.status();
  EXPECT_EQ(status::QuotaViolationsOf(third.status())[0].subject, "--max-sessions");

  v1::ComputeStreamlinesRequest request;
  request.set_dataset("builtin/abc");
  request.set_omit_geometry(true);
  for (int i = 0; i < 20; ++i) {
    v1::Vec3* seed = request.add_seeds();
    seed->set_x(1 + 0.2 * i), seed->set_y(2), seed->set_z(3);
  }
  request.mutable_params()->set_step_size(0.05);
  request.mutable_params()->set_max_steps(200);
  // Fill session a until its own budget refuses...
  request.set_session(a->name());
  absl::Status full;
  for (int i = 0; i < 1000 && full.ok(); ++i) full = c.ComputeStreamlines(request).status();
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(full.message().find("--session-mb"), std::string::npos) << full;
  ASSERT_FALSE(status::QuotaViolationsOf(full).empty()) << full;
  EXPECT_EQ(status::QuotaViolationsOf(full)[0].subject, "--session-mb");
  // ...then the same object in session b no longer fits the budget of all sessions.
  request.set_session(b->name());
  const absl::Status total = c.ComputeStreamlines(request).status();
  EXPECT_EQ(total.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(total.message().find("--sessions-mb"), std::string::npos) << total;
  ASSERT_FALSE(status::QuotaViolationsOf(total).empty()) << total;
  EXPECT_EQ(status::QuotaViolationsOf(total)[0].subject, "--sessions-mb");
  // Deleting session a frees both its memory and its place.
  ASSERT_TRUE(c.DeleteSession(a->name()).ok());
  EXPECT_TRUE(c.ComputeStreamlines(request).ok());
  EXPECT_TRUE(c.CreateSession(0).ok());
}


// --max-streams: one more Interact stream than allowed is refused naming the flag; closing one
// makes room.
class StreamLimitE2eTest : public CliSuite {
 protected:
  static void SetUpTestSuite() { StartServer({"--max-streams", "1"}); }
};

TEST_F(StreamLimitE2eTest, OneStreamTooManyIsRefusedNamingTheFlag) {
  client::ClearFlowClient c(server_->address(), std::chrono::seconds(60));
  auto session = c.CreateSession(0);
  ASSERT_TRUE(session.ok()) << session.status();
  v1::ComputeStreamlinesRequest lines;
  lines.set_dataset("builtin/saddle");
  lines.set_session(session->name());
  v1::Vec3* seed = lines.add_seeds();
  seed->set_x(0.1), seed->set_y(0.2), seed->set_z(0.3);
  lines.mutable_params()->set_step_size(0.05);
  auto object = c.ComputeStreamlines(lines);
  ASSERT_TRUE(object.ok()) << object.status();
  v1::InteractRequest first;
  first.set_request_id(1);
  first.set_session(session->name());
  first.add_items()->set_object(object->object());
  first.set_width(32);
  first.set_height(32);
  auto open = c.Interact();
  ASSERT_TRUE(open->Write(first));
  v1::Frame frame;
  if (!open->Read(&frame)) {
    const absl::Status s = open->Finish();
    ASSERT_TRUE(testing::SaysNoRenderer(s.message())) << s;
    CLEARFLOW_SKIP_WITHOUT_RENDERER(s.ToString());
  }
  {
    auto extra = c.Interact();
    extra->Write(first);
    EXPECT_FALSE(extra->Read(&frame));
    const absl::Status s = extra->Finish();
    EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted) << s;
    EXPECT_NE(s.message().find("--max-streams"), std::string::npos) << s;
  }
  open->WritesDone();
  while (open->Read(&frame)) {
  }
  EXPECT_TRUE(open->Finish().ok());
  // The server counts the ended stream out when gRPC is done with it: allow it a moment.
  bool served = false;
  for (int attempt = 0; attempt < 50 && !served; ++attempt) {
    auto again = c.Interact();
    again->Write(first);
    served = again->Read(&frame);
    again->WritesDone();
    while (again->Read(&frame)) {
    }
    const absl::Status s = again->Finish();
    if (!served) {
      ASSERT_EQ(s.code(), absl::StatusCode::kResourceExhausted) << s;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  EXPECT_TRUE(served) << "a stream closed, but a new one is still refused";
}

}  // namespace
}  // namespace clearflow::testing
