#include "server/service/request_checks.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/render/renderer.h"
#include "server/service/proto_convert.h"

namespace clearflow::server {

absl::StatusOr<StreamlinesInput> CheckStreamlinesRequest(
    const v1::ComputeStreamlinesRequest& request) {
  StreamlinesInput input;
  ASSIGN_OR_RETURN(input.seeds, SeedsFromProto(request.seeds(), "seeds"));
  ASSIGN_OR_RETURN(input.params, FromProto(request.params()));
  return input;
}

absl::StatusOr<std::pair<int, int>> ImageSize(uint32_t w, uint32_t h) {
  const int width = w == 0 ? 1024 : int(w);
  const int height = h == 0 ? 768 : int(h);
  const int max_side = render::kMaxImageSide;
  if (w > uint32_t(max_side) || h > uint32_t(max_side))
    return status::InvalidField(
        w > uint32_t(max_side) ? "width" : "height",
        absl::StrCat("must be in [1, ", max_side, "] (0 = ", w > uint32_t(max_side) ? 1024 : 768,
                     "), got ", w > uint32_t(max_side) ? w : h),
        absl::StrCat("width and height must be in [1, ", max_side, "], got ", width, "x", height));
  return std::pair<int, int>(width, height);
}

absl::StatusOr<render::ColorMapId> ParseColorMap(const std::string& name, int item) {
  std::string known;
  for (int i = 0; i < render::kNumColorMaps; ++i) {
    const auto id = static_cast<render::ColorMapId>(i);
    const std::string_view n = render::ColorMapName(id);
    if (name == n) return id;
    absl::StrAppend(&known, known.empty() ? "" : ", ", std::string(n));
  }
  return status::InvalidField(absl::StrCat("items[", item, "].color_map"),
                              absl::StrCat("'", name, "' is unknown; known: ", known));
}

absl::Status CheckRenderItem(const v1::RenderItem& item, int i) {
  if (!item.color_map().empty()) RETURN_IF_ERROR(ParseColorMap(item.color_map(), i).status());
  const double opacity = item.opacity() == 0 ? 1.0 : item.opacity();
  if (!(opacity > 0 && opacity <= 1))
    return status::InvalidField(
        absl::StrCat("items[", i, "].opacity"),
        absl::StrCat("must be in (0, 1] (0 = opaque), got ", item.opacity()),
        absl::StrCat("items[", i, "].opacity must be in (0, 1], got ", item.opacity()));
  if (item.color_size() != 0 && item.color_size() != 3)
    return status::InvalidField(absl::StrCat("items[", i, "].color"),
                                absl::StrCat("must have 3 entries (RGB), got ", item.color_size()));
  for (int c = 0; c < item.color_size(); ++c)
    if (!(item.color(c) >= 0 && item.color(c) <= 1))
      return status::InvalidField(absl::StrCat("items[", i, "].color[", c, "]"),
                                  absl::StrCat("must be in [0, 1], got ", item.color(c)));
  if (item.range_size() != 0 && item.range_size() != 2)
    return status::InvalidField(absl::StrCat("items[", i, "].range"),
                                absl::StrCat("must have 2 entries, got ", item.range_size()));
  for (int r = 0; r < item.range_size(); ++r)
    if (!(std::abs(item.range(r)) <= kMaxAbsCoordinate))
      return status::InvalidField(absl::StrCat("items[", i, "].range[", r, "]"),
                                  absl::StrCat("must be finite and within +-", kMaxAbsCoordinate,
                                               ", got ", item.range(r)));
  // Per-vertex opacity: control points (value, opacity) with increasing values.
  if (item.opacity_points_size() % 2 != 0 || (!item.opacity_by().empty() && item.opacity_points_size() < 2))
    return status::InvalidField(
        absl::StrCat("items[", i, "].opacity_points"),
        absl::StrCat("must hold value, opacity pairs (at least one with opacity_by), got ",
                     item.opacity_points_size(), " numbers"));
  if (item.opacity_by().empty() && item.opacity_points_size() > 0)
    return status::InvalidField(absl::StrCat("items[", i, "].opacity_by"),
                                "must name a point array when opacity_points are given");
  for (int k = 0; k + 1 < item.opacity_points_size(); k += 2) {
    const double value = item.opacity_points(k), alpha = item.opacity_points(k + 1);
    if (!(std::abs(value) <= kMaxAbsCoordinate) || !(alpha >= 0 && alpha <= 1) ||
        (k > 0 && !(value > item.opacity_points(k - 2))))
      return status::InvalidField(
          absl::StrCat("items[", i, "].opacity_points[", k, "]"),
          absl::StrCat("control point (", value, ", ", alpha,
                       ") must have a finite value above the previous one and an opacity in [0, 1]"));
  }
  const v1::LineStyle style = item.line_style();
  if (style != v1::LINE_STYLE_UNSPECIFIED && style != v1::LINE_STYLE_TUBE &&
      style != v1::LINE_STYLE_LINE && style != v1::LINE_STYLE_RIBBON)
    return status::InvalidField(
        absl::StrCat("items[", i, "].line_style"),
        absl::StrCat(int(style), " is not one of TUBE (1), LINE (2), RIBBON (3)"),
        absl::StrCat("items[", i, "].line_style ", int(style),
                     " is not one of TUBE (1), LINE (2), RIBBON (3)"));
  const double width = item.line_width();
  if (width != 0 && !(width >= kMinLineWidth && width <= kMaxLineWidth))
    return status::InvalidField(absl::StrCat("items[", i, "].line_width"),
                                absl::StrCat("must be 0 (automatic) or in [", kMinLineWidth, ", ",
                                             kMaxLineWidth, "], got ", width));
  return absl::OkStatus();
}

absl::Status CheckCamera(const v1::Camera& c) {
  const float azimuth = float(c.azimuth_deg()), elevation = float(c.elevation_deg());
  if (!std::isfinite(azimuth) || !std::isfinite(elevation) || std::abs(elevation) >= 90.0f)
    return status::InvalidField(
        std::isfinite(azimuth) ? "camera.elevation_deg" : "camera.azimuth_deg",
        std::isfinite(azimuth) ? "must be in (-90, 90)" : "must be finite",
        "camera.azimuth_deg must be finite and camera.elevation_deg in (-90, 90)");
  if (c.zoom() != 0 && !(c.zoom() >= kMinZoom && c.zoom() <= kMaxZoom))
    return status::InvalidField("camera.zoom", absl::StrCat("must be in [", kMinZoom, ", ", kMaxZoom,
                                                            "] (0 = 1), got ", c.zoom()));
  if (c.has_pivot()) {
    const v1::Vec3& p = c.pivot();
    for (double v : {p.x(), p.y(), p.z()})
      if (!(std::abs(v) <= kMaxAbsCoordinate))
        return status::InvalidField(
            "camera.pivot", absl::StrCat("must have finite coordinates within +-", kMaxAbsCoordinate,
                                         ", got (", p.x(), ", ", p.y(), ", ", p.z(), ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::pair<int, int>> CheckRenderRequest(const v1::RenderRequest& request) {
  ASSIGN_OR_RETURN(const auto size, ImageSize(request.width(), request.height()));
  if (request.items_size() == 0)
    return status::InvalidField("items", "must name at least one object to draw");
  if (request.png_level() > 9)
    return status::InvalidField("png_level",
                                absl::StrCat("must be in [0, 9], got ", request.png_level()));
  for (int i = 0; i < request.items_size(); ++i)
    RETURN_IF_ERROR(CheckRenderItem(request.items(i), i));
  RETURN_IF_ERROR(CheckCamera(request.camera()));
  if (request.pick_size() > kMaxPicks)
    return status::InvalidField("pick", absl::StrCat("holds ", request.pick_size(),
                                                     " pixels, above the limit of ", kMaxPicks));
  return size;
}

}  // namespace clearflow::server
