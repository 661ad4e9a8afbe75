// The interactive verb's steps file (`clearflow interactive --steps FILE`): a script of camera
// and live-object changes, one InteractRequest a line. A library of its own
// (clearflow_cli_parsers) so that the fuzz targets in tests/fuzz reach the parser the CLI runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "clearflow/v1/clearflow_service.pb.h"

namespace clearflow::cli {

// A steps file holds one request a line: KEY=VALUE changes applied to the current state, then
// the request is sent. '#' starts a comment; a blank line re-sends the current state.
//   camera:  azimuth=DEG elevation=DEG zoom=F
//   live object (drawn as item "live/live", recomputed by the server when its recipe changes):
//            kind=streamlines|stream-surface|pathlines|path-surface dataset=NAME
//            rake=x0,y0,z0:x1,y1,z1 count=N (seeds on the rake; streamlines, path lines)
//            seed=x,y,z (moves the rake's / seed line's midpoint there)
//            seed-line=x0,y0,z0:x1,y1,z1 seed-points=N length=L (surfaces)
//            time-step=K (field step) seed-time=T (path lines / surfaces) step=H max-steps=N
//            kind=glyphs: preset=box|manifold threshold=T stride=N
//            kind=split object=SESSION_OBJECT levels=N cuts=streamlines|timelines|both explode=F
//              node=ID (the node shown, default 0 = the root) or show=exploded (the leaves apart)
//   style of the live item (or of the first --item without a live object):
//            color-by=ARRAY color-map=NAME opacity=F

// What the script starts from: the session and size of the first request, the camera before
// any change, and how lines are drawn (the interactive verb's --session --width --height
// --azimuth --elevation --zoom --lines --ribbons --legend).
struct StepsOptions {
  std::string session;
  double azimuth = 30, elevation = 25, zoom = 1;
  uint32_t width = 1024, height = 768;
  bool lines = false, ribbons = false, legend = false;
};

// One request per script line, `fixed` (the --item ones) drawn with the live object. The first
// carries the scene; later ones carry the live object only when its recipe changed and the
// items only when the style changed. InvalidArgument naming `path`:line for a bad line, past
// 100,000 steps, or when the first request has nothing to draw.
absl::StatusOr<std::vector<v1::InteractRequest>> ParseSteps(
    absl::string_view script, const std::string& path, const StepsOptions& o,
    const std::vector<v1::RenderItem>& fixed);
// ParseSteps of the file's text; NotFound when it cannot be read.
absl::StatusOr<std::vector<v1::InteractRequest>> ReadSteps(
    const std::string& path, const StepsOptions& o, const std::vector<v1::RenderItem>& fixed);

}  // namespace clearflow::cli
