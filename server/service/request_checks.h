// What a request can get wrong on its own, checked before any dataset, session or GPU is
// touched: pure functions of the message, so the handlers and the fuzz targets (tests/fuzz)
// run the same checks. Each answers InvalidArgument (ResourceExhausted past a size limit)
// naming the field and the limit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "common/integrate/integral_curves.h"
#include "common/math/vec3.h"
#include "server/render/color_map.h"

namespace clearflow::server {

// --- ComputeStreamlines ---

struct StreamlinesInput {
  std::vector<math::Vec3> seeds;
  integrate::CurveParams params;
};
// 1 to integrate::kMaxSeeds finite seeds and valid params.
absl::StatusOr<StreamlinesInput> CheckStreamlinesRequest(
    const v1::ComputeStreamlinesRequest& request);

// --- Render, Interact (what a frame is drawn with) ---

// Bounds on what a frame accepts: past them the numbers only overflow the float camera and
// geometry maths (a zoom of 1e300 is a division by infinity), they never draw anything useful.
inline constexpr double kMinZoom = 1e-6, kMaxZoom = 1e6;
inline constexpr double kMinLineWidth = 1e-12, kMaxLineWidth = 1e12;  // scene units or pixels
inline constexpr double kMaxAbsCoordinate = 1e30;  // pivot, colour range ends
inline constexpr int kMaxPicks = 4096;

// Requested size with the defaults (0 -> 1024 x 768) applied; InvalidArgument past
// render::kMaxImageSide.
absl::StatusOr<std::pair<int, int>> ImageSize(uint32_t width, uint32_t height);

// The colour map `name` names; InvalidArgument naming items[item].color_map and the known ones.
absl::StatusOr<render::ColorMapId> ParseColorMap(const std::string& name, int item);

// items[i]'s style: color_map known, opacity in (0, 1] (0 = opaque), color 3 entries in [0, 1],
// range 2 finite entries within kMaxAbsCoordinate, line_style known, line_width 0 (automatic)
// or in [kMinLineWidth, kMaxLineWidth]. Not the object, which only the session store knows.
absl::Status CheckRenderItem(const v1::RenderItem& item, int i);

// A finite azimuth, elevation in (-90, 90), zoom 0 (= 1) or in [kMinZoom, kMaxZoom], a pivot
// with finite coordinates within kMaxAbsCoordinate.
absl::Status CheckCamera(const v1::Camera& camera);

// Size, png_level, at least one item (each CheckRenderItem), the camera, at most kMaxPicks
// pick pixels. Returns the image size.
absl::StatusOr<std::pair<int, int>> CheckRenderRequest(const v1::RenderRequest& request);

}  // namespace clearflow::server
