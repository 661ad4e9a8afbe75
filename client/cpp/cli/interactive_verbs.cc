// Verbs for the interactive stream: `interactive` turns the camera step by step over an open
// Interact stream (or plays a script of camera and parameter changes, --steps) and writes the
// frames as numbered PNGs; `import` uploads a .vtp into a session.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/cpp/cli/cli_context.h"
#include "client/cpp/cli/integral_options.h"
#include "client/cpp/cli/steps_file.h"
#include "client/cpp/live_view.h"

namespace clearflow::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The steps file's defaults (session, size, camera, line style) come from these options too.
struct InteractiveOptions : StepsOptions {
  std::vector<std::string> items;
  int frames = 36;
  double azimuth_step = 10;
  double rate_hz = 0;  // 0 = send as fast as possible
  bool silhouettes = false;
  std::string out_dir;
  std::string live_view;  // HOST:PORT of the browser live view, empty = none
  bool control = false;   // the live view's drag / wheel move the camera, until interrupted
  std::string steps;  // script of changes, one request a line
};

// --control runs until SIGINT / SIGTERM: the writer polls this flag (a signal handler may only set it).
std::atomic<bool> g_interrupted{false};
void OnInterrupt(int) { g_interrupted = true; }

// Nearest-rank percentile of a sorted, non-empty vector.
double Percentile(const std::vector<double>& sorted, double p) {
  const size_t rank = size_t(std::ceil(p / 100.0 * double(sorted.size())));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

int RunInteractive(CliContext& c, const InteractiveOptions& o) {
  if (o.frames < 1) return Fail(absl::InvalidArgumentError("--frames must be >= 1"));
  if (!(o.rate_hz >= 0)) return Fail(absl::InvalidArgumentError("--rate must be >= 0"));
  if (o.items.empty() && o.steps.empty())
    return Fail(absl::InvalidArgumentError("--item is required (or --steps with a live object)"));
  std::vector<v1::RenderItem> fixed;
  for (const std::string& spec : o.items) {
    auto item = ParseRenderItem(spec, o.legend);
    if (!item.ok()) return Fail(item.status());
    if (o.lines) item->set_line_style(v1::LINE_STYLE_LINE);
    if (o.ribbons) item->set_line_style(v1::LINE_STYLE_RIBBON);
    fixed.push_back(*item);
  }
  std::vector<v1::InteractRequest> requests;
  if (!o.steps.empty()) {
    auto steps = ReadSteps(o.steps, o, fixed);
    if (!steps.ok()) return Fail(steps.status());
    requests = std::move(*steps);
  } else {
    for (int i = 0; i < (o.control ? 1 : o.frames); ++i) {
      v1::InteractRequest request;
      if (i == 0) {  // later requests keep the scene and size
        request.set_session(o.session);
        for (const v1::RenderItem& item : fixed) *request.add_items() = item;
        request.set_width(o.width);
        request.set_height(o.height);
      }
      v1::Camera* camera = request.mutable_camera();
      camera->set_azimuth_deg(o.azimuth + i * o.azimuth_step);
      camera->set_elevation_deg(o.elevation);
      camera->set_zoom(o.zoom);
      requests.push_back(std::move(request));
    }
  }
  for (v1::InteractRequest& request : requests) request.set_silhouettes(o.silhouettes);  // ids: when sent
  if (o.control && o.live_view.empty())
    return Fail(absl::InvalidArgumentError("--control needs --live-view HOST:PORT (the browser that controls)"));
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec)
      return Fail(
          absl::InvalidArgumentError(absl::StrCat("--out-dir '", o.out_dir, "': ", ec.message())));
  }

  std::unique_ptr<client::LiveView> live_view;
  if (!o.live_view.empty()) {
    auto started = client::LiveView::Start(o.live_view);
    if (!started.ok()) return Fail(started.status());
    live_view = std::move(*started);
    std::fprintf(stderr, "live view: %s%s\n", live_view->url().c_str(),
                 o.control ? " (drag to turn, wheel to zoom; Ctrl-C ends)" : "");
  }
  // --control: the browser's camera, sent as requests by the writer below as it changes.
  struct BrowserCamera {
    std::mutex mu;
    std::condition_variable moved;
    double azimuth = 0, elevation = 0, zoom = 1;
    uint64_t version = 0;
    // A click on the page (a pixel to pick), and the live seeding object a hit moves its point of
    // interest to: sent by the writer with the next request.
    std::optional<std::pair<uint32_t, uint32_t>> pick;
    std::optional<v1::LiveObject> seeding;
    bool seeding_moved = false;
  } browser;
  // The live seed_surfaces object of the script (its last recipe): a click moves its point.
  for (const v1::InteractRequest& r : requests)
    for (const v1::LiveObject& l : r.live())
      if (l.has_seed_surfaces()) browser.seeding = l;
  browser.azimuth = o.azimuth;
  browser.elevation = o.elevation;
  browser.zoom = o.zoom;
  if (o.control) {
    g_interrupted = false;
    std::signal(SIGINT, OnInterrupt);
    std::signal(SIGTERM, OnInterrupt);
    live_view->SetCameraHandler([&browser](std::optional<double> az, std::optional<double> el, std::optional<double> zoom) {
      std::lock_guard<std::mutex> lock(browser.mu);
      if (az || el || zoom) {
        if (az) browser.azimuth = *az;
        if (el) browser.elevation = std::clamp(*el, -89.0, 89.0);
        if (zoom) browser.zoom = std::clamp(*zoom, 0.01, 100.0);
        ++browser.version;
        browser.moved.notify_all();
      }
      return json{{"azimuth", browser.azimuth}, {"elevation", browser.elevation}, {"zoom", browser.zoom}}.dump();
    });
    live_view->SetPickHandler([&browser](uint32_t x, uint32_t y) {
      std::lock_guard<std::mutex> lock(browser.mu);
      browser.pick = {x, y};
      ++browser.version;
      browser.moved.notify_all();
      return json{{"x", x}, {"y", y}, {"seeding", browser.seeding.has_value()}}.dump();
    });
  }

  std::unique_ptr<client::InteractStream> stream = c.Client().Interact();
  std::vector<Clock::time_point> sent;  // per request sent, by id - 1
  sent.reserve(requests.size());
  std::mutex sent_mu;  // the writer stamps, the reader reads the stamps
  auto stamp_and_write = [&](v1::InteractRequest& request) {
    {
      std::lock_guard<std::mutex> lock(sent_mu);
      sent.push_back(Clock::now());
      request.set_request_id(sent.size());
    }
    return stream->Write(request);
  };
  std::thread writer([&] {
    const auto start = Clock::now();
    for (size_t i = 0; i < requests.size(); ++i) {
      if (o.rate_hz > 0)
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(double(i) / o.rate_hz)));
      if (!stamp_and_write(requests[i])) return;  // the server ended the stream
    }
    // --control: one request per browser move (the newest when several came meanwhile), until
    // Ctrl-C / SIGTERM.
    for (uint64_t seen = 0; o.control && !g_interrupted;) {
      v1::InteractRequest request;
      {
        std::unique_lock<std::mutex> lock(browser.mu);
        if (!browser.moved.wait_for(lock, std::chrono::milliseconds(100), [&] { return browser.version > seen; }))
          continue;
        seen = browser.version;
        request.mutable_camera()->set_azimuth_deg(browser.azimuth);
        request.mutable_camera()->set_elevation_deg(browser.elevation);
        request.mutable_camera()->set_zoom(browser.zoom);
        if (browser.pick) {
          v1::Pixel* pixel = request.add_pick();
          pixel->set_x(browser.pick->first);
          pixel->set_y(browser.pick->second);
          browser.pick.reset();
        }
        if (browser.seeding_moved) {
          *request.add_live() = *browser.seeding;
          browser.seeding_moved = false;
        }
      }
      request.set_silhouettes(o.silhouettes);
      if (!stamp_and_write(request)) return;
    }
    stream->WritesDone();
  });

  json frames = json::array();
  std::vector<double> latencies;  // per request: until the first frame answering it or a newer one
  uint64_t answered = 0, dropped = 0;
  Clock::time_point last_arrival;
  v1::Frame frame;
  int count = 0;
  absl::Status write_error;
  while (stream->Read(&frame)) {
    const auto arrival = Clock::now();
    last_arrival = arrival;
    ++count;
    const uint64_t id = frame.request_id();
    {
      std::lock_guard<std::mutex> lock(sent_mu);
      if (id >= 1 && id <= uint64_t(sent.size()))
        for (uint64_t r = answered + 1; r <= id; ++r)
          latencies.push_back(std::chrono::duration<double>(arrival - sent[r - 1]).count());
    }
    answered = std::max(answered, id);
    dropped += frame.dropped();
    // A click that hit the geometry: the live seeding's new point of interest (recomputed with
    // the next request, which the writer sends at once).
    for (const v1::PickResult& pick : frame.picks()) {
      if (!pick.hit()) continue;
      std::lock_guard<std::mutex> lock(browser.mu);
      if (!browser.seeding) break;
      *browser.seeding->mutable_seed_surfaces()->mutable_point() = pick.point();
      browser.seeding_moved = true;
      ++browser.version;
      browser.moved.notify_all();
      std::fprintf(stderr, "live view: point of interest (%g, %g, %g)\n", pick.point().x(), pick.point().y(),
                   pick.point().z());
    }
    if (live_view) live_view->Publish(frame.png());
    std::string path;
    if (!o.out_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.png", count);
      path = (std::filesystem::path(o.out_dir) / name).string();
      if (absl::Status s = WriteFile(path, frame.png()); !s.ok() && write_error.ok()) {
        write_error = s;
        stream->Cancel();
      }
    }
    frames.push_back({{"frame", count},
                      {"request_id", id},
                      {"dropped", frame.dropped()},
                      {"bytes", frame.png().size()},
                      {"compute_seconds", frame.compute_seconds()},
                      {"render_seconds", frame.render_seconds()},
                      {"encode_seconds", frame.encode_seconds()},
                      {"recomputed", frame.recomputed()},
                      {"out", path}});
  }
  writer.join();
  const int num_requests = int(sent.size());
  const absl::Status status = stream->Finish();
  if (!write_error.ok()) return Fail(write_error);
  if (!status.ok()) return Fail(status);

  std::vector<double> sorted = latencies;
  std::sort(sorted.begin(), sorted.end());
  const double p50 = sorted.empty() ? 0 : Percentile(sorted, 50);
  const double p99 = sorted.empty() ? 0 : Percentile(sorted, 99);
  const double span =
      count > 0 ? std::chrono::duration<double>(last_arrival - sent.front()).count() : 0;
  const double fps = span > 0 ? count / span : 0;
  if (c.json_output) {
    json summary = json{{"requests", num_requests},       {"frames", count},
                      {"dropped", dropped},         {"last_request_id", answered},
                      {"latency_p50_seconds", p50}, {"latency_p99_seconds", p99},
                      {"frames_per_second", fps},   {"per_frame", frames}};
    if (live_view) summary["live_view"] = live_view->url();
    std::cout << summary.dump(2) << std::endl;
  } else {
    std::printf(
        "%d requests -> %d frames (%llu coalesced away)%s%s; latency p50 %.3f s, p99 "
        "%.3f s; %.2f frames/s\n",
        num_requests, count, (unsigned long long)dropped, o.out_dir.empty() ? "" : " in ",
        o.out_dir.c_str(), p50, p99, fps);
  }
  return 0;
}

int RunImport(CliContext& c, const std::string& session, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(absl::NotFoundError(absl::StrCat("cannot open '", path, "'")));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  auto info = c.Client().ImportObject(session, bytes.str(),
                                      std::filesystem::path(path).filename().string());
  if (!info.ok()) return Fail(info.status());
  if (c.json_output)
    std::cout << json{{"object", info->name()},
                      {"points", info->points()},
                      {"lines", info->lines()},
                      {"triangles", info->triangles()},
                      {"bytes", info->bytes()}}
                     .dump(2)
              << std::endl;
  else
    std::printf("%s (%llu points, %llu triangles)\n", info->name().c_str(),
                (unsigned long long)info->points(), (unsigned long long)info->triangles());
  return 0;
}

}  // namespace

void AddInteractiveVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  {
    auto o = std::make_shared<InteractiveOptions>();
    auto* command = app.add_subcommand(
        "interactive",
        "stream camera steps to the server and its frames to numbered PNGs (latest wins: "
        "requests sent faster than the server renders are coalesced)");
    command->add_option("--session", o->session, "sessions/ID the objects belong to");
    command
        ->add_option("--item", o->items,
                     "OBJECT[:COLOR_BY[:COLOR_MAP[:OPACITY]]] (repeatable), as for render");
    command->add_option("--frames", o->frames, "camera steps to send")->capture_default_str();
    command->add_option("--azimuth", o->azimuth, "first azimuth, degrees")->capture_default_str();
    command->add_option("--azimuth-step", o->azimuth_step, "degrees per step")
        ->capture_default_str();
    command->add_option("--elevation", o->elevation, "degrees")->capture_default_str();
    command->add_option("--zoom", o->zoom, "1 = fit the scene")->capture_default_str();
    command->add_option("--rate", o->rate_hz, "requests per second (0 = as fast as possible)")
        ->capture_default_str();
    command->add_option("--width", o->width, "pixels")->capture_default_str();
    command->add_option("--height", o->height, "pixels")->capture_default_str();
    command->add_flag("--silhouettes", o->silhouettes, "draw contour edges");
    command->add_flag("--lines", o->lines, "draw curves as illuminated lines");
    command->add_flag("--ribbons", o->ribbons,
                      "draw curves as stream ribbons (twisted by the flow when they carry velocity and vorticity)")
        ->excludes("--lines");
    command->add_flag("--legend", o->legend, "colour legend for each coloured item");
    command->add_option("--out-dir", o->out_dir, "write frame_0001.png ... here");
    command->add_flag("--control", o->control,
                      "with --live-view: the browser's drag turns and its wheel zooms the camera (one request per "
                      "move), and a click on the geometry moves a live seed-surfaces object's point of interest "
                      "there; runs until Ctrl-C (--frames, --azimuth-step, --steps then set only the first view)");
    command->add_option("--live-view", o->live_view,
                        "HOST:PORT: show the frames live in a browser at http://HOST:PORT/ (PORT 0: any free "
                        "port; the URL is printed on stderr)");
    command->add_option(
        "--steps", o->steps,
        "script of changes, one request a line of KEY=VALUE: azimuth elevation zoom (camera); "
        "color-by color-map opacity (style); kind=streamlines|stream-surface|pathlines|"
        "path-surface dataset rake count seed seed-line seed-points length time-step seed-time "
        "step max-steps (a live object the server recomputes when they change); replaces "
        "--frames and --azimuth-step");
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, o] { return RunInteractive(c, *o); }});
  }
  {
    auto session = std::make_shared<std::string>();
    auto path = std::make_shared<std::string>();
    auto* command =
        app.add_subcommand("import", "upload a .vtp (points, lines, triangles) into a session");
    command->add_option("--session", *session, "sessions/ID")->required();
    command->add_option("vtp", *path, ".vtp file")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, session, path] { return RunImport(c, *session, *path); }});
  }
}

}  // namespace clearflow::cli
