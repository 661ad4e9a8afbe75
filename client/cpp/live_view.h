// A live view of the interactive stream in a web browser, for the thin desktop: the CLI serves
// the frames it receives over plain HTTP on a local port (open http://HOST:PORT/, or forward the
// port over ssh). No GUI toolkit and no display are needed on either side.
//   GET /           a page showing /stream
//   GET /stream     multipart/x-mixed-replace: one image/png part per new frame (latest wins: a
//                   browser that reads slower than frames arrive skips to the newest); each frame
//                   is followed at once by the next part's headers, so a still camera's frame shows
//   GET /frame.png  the newest frame (404 before the first)
//   GET /camera[?azimuth=DEG&elevation=DEG&zoom=F]  with a camera handler (SetCameraHandler):
//                   the page's drag / wheel moves, answered with the camera as JSON; the page
//                   sends the next move only when the last one was answered (latest wins)
//   GET /pick?x=PX&y=PY  with a pick handler (SetPickHandler): a click on the image at that pixel
//                   (e.g. a new point of interest for live seeding), answered with the handler's JSON
// Blocking sockets (Boost.Asio), one thread per connection: a handful of viewers at most; a viewer
// that reads nothing for 5 s is dropped.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"

namespace clearflow::client {

class LiveView {
 public:
  // Listens on "HOST:PORT" (PORT 0: an ephemeral one, see port()). InvalidArgument naming the
  // address when it is malformed or cannot be bound.
  static absl::StatusOr<std::unique_ptr<LiveView>> Start(const std::string& address);
  ~LiveView();  // closes every connection and joins the threads
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  int port() const { return port_; }
  std::string url() const;
  // The newest frame (PNG bytes); wakes the /stream connections.
  void Publish(std::string png);
  // Camera moves from the page: the handler gets the parameters given (unset = unchanged) and
  // returns the camera after the move as a JSON object. Without one, /camera is 404 and the page
  // only watches. Set before the first viewer connects.
  using CameraHandler = std::function<std::string(std::optional<double> azimuth, std::optional<double> elevation,
                                                   std::optional<double> zoom)>;
  void SetCameraHandler(CameraHandler handler);
  // Clicks on the page: GET /pick?x=..&y=.. with the image pixel clicked; the handler's JSON is
  // the answer. Without one, /pick is 404. Set before the first viewer connects.
  using PickHandler = std::function<std::string(uint32_t x, uint32_t y)>;
  void SetPickHandler(PickHandler handler);

 private:
  struct Impl;
  explicit LiveView(std::unique_ptr<Impl> impl, std::string host, int port);
  std::unique_ptr<Impl> impl_;
  std::string host_;
  int port_ = 0;
};

}  // namespace clearflow::client
