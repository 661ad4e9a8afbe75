// clearflow-server: serves datasets, derived attributes, integral structures and renders over
// gRPC.   clearflow-server --listen 127.0.0.1:50071 --data-root /data
// Boost.Asio runs the control loop (SIGINT/SIGTERM shut down gracefully: new calls are refused,
// in-flight ones get a few seconds to finish, then the worker pool drains; a timer expires idle
// sessions) and the worker pool that runs every compute and render job. Logs are JSON lines
// on stderr, one per request.
#include <utility>  // before Boost.Asio: GCC 12 + Boost 1.74 in C++20 need std::exchange

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

#include <CLI/CLI.hpp>

#include "server/dataset/dataset_registry.h"
#include "server/log/log.h"
#include "server/render/heap_policy.h"
#include "server/render/render_thread.h"
#include "server/service/clearflow_service.h"
#include "server/service/worker_pool.h"
#include "server/session/session_store.h"

namespace {

void WritePortFile(const std::string& path, int port) {
  // Write then rename, so a reader never sees a half-written number.
  const std::string tmp = path + ".tmp";
  if (FILE* f = std::fopen(tmp.c_str(), "w")) {
    std::fprintf(f, "%d\n", port);
    std::fclose(f);
    std::filesystem::rename(tmp, path);
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace log = clearflow::server::log;
  CLI::App app{"ClearFlow server: remote visualization of fluid-flow simulations"};
  std::string listen = "127.0.0.1:50071";
  std::string data_root;
  std::string port_file;
  size_t cache_mb = 2048;
  size_t session_mb = 2048;
  size_t sessions_mb = 8192;
  size_t max_sessions = 1024;
  size_t max_streams = 64;
  unsigned session_ttl_s = 1800;
  bool no_render = false;
  int workers = 0;
  size_t max_queued = 64;
  std::string log_level = "info";
  unsigned drain_s = 5;
  app.add_option("--listen", listen, "HOST:PORT to listen on (port 0 picks a free one)")
      ->capture_default_str();
  app.add_option("--data-root", data_root, "folder whose supported files become datasets")
      ->check(CLI::ExistingDirectory);
  app.add_option("--port-file", port_file, "write the bound port to this file once serving");
  app.add_option("--cache-mb", cache_mb,
                 "memory for cached data, MiB: derived fields of recently used steps (LRU) and "
                 "each dataset's loaded time steps")
      ->capture_default_str();
  app.add_option("--session-mb", session_mb, "memory budget of one session's objects, MiB")
      ->capture_default_str();
  app.add_option("--sessions-mb", sessions_mb,
                 "memory budget of all sessions' objects together, MiB")
      ->check(CLI::Range(size_t{1}, size_t{1} << 24))
      ->capture_default_str();
  app.add_option("--max-sessions", max_sessions, "sessions that may exist at once")
      ->check(CLI::Range(size_t{1}, size_t{1} << 20))
      ->capture_default_str();
  app.add_option("--max-streams", max_streams, "interactive streams that may be open at once")
      ->check(CLI::Range(size_t{1}, size_t{1} << 16))
      ->capture_default_str();
  app.add_option("--session-ttl", session_ttl_s, "default idle seconds before a session expires")
      ->capture_default_str();
  app.add_flag("--no-render", no_render, "do not start the EGL renderer");
  app.add_option("--workers", workers,
                 "threads running compute and render jobs (0 = hardware threads)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--max-queued", max_queued,
                 "jobs that may wait for a worker; beyond that calls get RESOURCE_EXHAUSTED")
      ->check(CLI::Range(size_t{1}, size_t{1} << 20))
      ->capture_default_str();
  app.add_option("--log-level", log_level, "debug, info, warn, error or off")
      ->check(CLI::IsMember({"debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--drain-seconds", drain_s,
                 "on SIGINT/SIGTERM, how long in-flight calls may run before they are cancelled")
      ->check(CLI::Range(0u, 3600u))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  log::SetLevel(*log::ParseLevel(log_level));

  clearflow::server::DatasetRegistry::Options options;
  options.data_root = data_root;
  options.step_cache_bytes = cache_mb << 20;
  options.derived_cache_bytes = cache_mb << 20;
  clearflow::server::DatasetRegistry registry(options);
  clearflow::server::SessionStore::Options session_options;
  session_options.per_session_bytes = session_mb << 20;
  session_options.total_bytes = sessions_mb << 20;
  session_options.max_sessions = max_sessions;
  session_options.default_ttl = std::chrono::seconds(session_ttl_s);
  clearflow::server::SessionStore sessions(session_options);

  // The renderer owns an EGL context on its own thread; a machine without EGL still serves
  // everything else, and Render answers UNAVAILABLE with the reason.
  std::unique_ptr<clearflow::render::RenderThread> renderer;
  std::string renderer_error = "started with --no-render";
  if (!no_render) {
    clearflow::render::KeepFreedHeapMapped();  // before the first frame (heap_policy.h)
    auto started = clearflow::render::RenderThread::Start();
    if (started.ok()) {
      renderer = std::move(*started);
      const auto& info = renderer->info();
      log::Info("renderer", {{"gl_renderer", info.gl_renderer},
                             {"gl_version", info.gl_version},
                             {"egl_platform", info.platform}});
    } else {
      renderer_error = std::string(started.status().message());
      log::Warn("no renderer", {{"error", renderer_error}});
    }
  }
  clearflow::server::WorkerPool pool({workers, max_queued});
  clearflow::server::ClearFlowServiceImpl service(registry, sessions, pool, renderer.get(),
                                                  renderer_error);
  service.set_max_streams(max_streams);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port);
  builder.SetMaxReceiveMessageSize(64 << 20);
  builder.SetMaxSendMessageSize(512 << 20);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    log::Error("cannot listen", {{"listen", listen}});
    return 1;
  }
  server->GetHealthCheckService()->SetServingStatus("clearflow.v1.ClearFlowService", true);
  const std::string host = listen.substr(0, listen.rfind(':'));
  log::Info("listening", {{"address", host + ":" + std::to_string(port)},
                          {"data_root", data_root},
                          {"workers", pool.workers()},
                          {"max_queued", max_queued},
                          {"cache_mb", cache_mb}});
  if (!port_file.empty()) WritePortFile(port_file, port);

  boost::asio::io_context control;
  boost::asio::signal_set signals(control, SIGINT, SIGTERM);
  boost::asio::steady_timer expiry(control);
  std::function<void()> schedule_expiry = [&] {
    expiry.expires_after(std::chrono::seconds(10));
    expiry.async_wait([&](const boost::system::error_code& ec) {
      if (ec) return;
      if (size_t n = sessions.ExpireIdle(); n > 0) log::Info("sessions expired", {{"count", n}});
      schedule_expiry();
    });
  };
  schedule_expiry();
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    log::Info("draining", {{"signal", signal},
                           {"queued", pool.queued()},
                           {"running", pool.running()},
                           {"drain_seconds", drain_s}});
    expiry.cancel();
    server->GetHealthCheckService()->Shutdown();
    // Interact streams are open-ended: each answers the request in hand, then ends.
    service.DrainStreams();
    // New calls are refused at once; in-flight ones (and the pool jobs they wait for) may
    // finish until the deadline, after which gRPC cancels them, which their OperationControl
    // sees at the next cancellation point.
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(drain_s));
  });
  std::thread waiter([&] { server->Wait(); });
  control.run();
  waiter.join();
  service.WaitForStreams();  // their threads use the pool, the sessions and the renderer
  pool.Shutdown();
  log::Info("stopped");
  return 0;
}
