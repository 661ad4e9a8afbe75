// ComputeGlyphs: dataset + per-attribute relevance and coherency settings (or a preset) ->
// common/glyphs' layout, stored as a "glyphs" object, and optionally the clutter figures of the
// technique's three stages (regular grid, relevance only, relevance + pruning) measured with
// the visibility engine against the glyphs' own triangles.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status/field_violation.h"
#include "common/glyphs/glyph_poly_data.h"
#include "common/glyphs/presets.h"
#include "common/io/vtp_writer.h"
#include "common/status/status_macros.h"
#include "common/visibility/ray_scene.h"
#include "common/visibility/view_figures.h"
#include "server/render/glyph_geometry.h"
#include "server/service/clearflow_service.h"
#include "server/service/glyph_scene.h"
#include "server/service/guarded.h"
#include "server/service/scene_builder.h"

namespace clearflow::server {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr double kDefaultThreshold = 0.9;
constexpr int kDefaultMaxRadius = 8;
constexpr uint32_t kMaxStride = 4096;
// The clutter figures' image: enough pixels for stable fractions, a fraction of a second.
constexpr int kClutterWidth = 512, kClutterHeight = 384;

absl::StatusOr<glyphs::GlyphAttribute> FromProto(v1::GlyphAttribute a, const std::string& field) {
  switch (a) {
    case v1::GLYPH_ATTRIBUTE_VELOCITY: return glyphs::GlyphAttribute::kVelocity;
    case v1::GLYPH_ATTRIBUTE_VORTICITY: return glyphs::GlyphAttribute::kVorticity;
    case v1::GLYPH_ATTRIBUTE_STRAIN: return glyphs::GlyphAttribute::kStrain;
    default: break;
  }
  return status::InvalidField(field, absl::StrCat(int(a), " is not one of VELOCITY (1), VORTICITY (2), STRAIN (3)"));
}

v1::GlyphAttribute ToProto(glyphs::GlyphAttribute a) {
  switch (a) {
    case glyphs::GlyphAttribute::kVelocity: return v1::GLYPH_ATTRIBUTE_VELOCITY;
    case glyphs::GlyphAttribute::kVorticity: return v1::GLYPH_ATTRIBUTE_VORTICITY;
    case glyphs::GlyphAttribute::kStrain: break;
  }
  return v1::GLYPH_ATTRIBUTE_STRAIN;
}

absl::StatusOr<glyphs::CoherencyMeasure> FromProto(v1::CoherencyMeasure m, const std::string& field) {
  switch (m) {
    case v1::COHERENCY_MEASURE_UNSPECIFIED:
    case v1::COHERENCY_MEASURE_BOTH: return glyphs::CoherencyMeasure::kBoth;
    case v1::COHERENCY_MEASURE_MAGNITUDE: return glyphs::CoherencyMeasure::kMagnitude;
    case v1::COHERENCY_MEASURE_ORIENTATION: return glyphs::CoherencyMeasure::kOrientation;
    default: break;
  }
  return status::InvalidField(field, absl::StrCat(int(m), " is not one of MAGNITUDE (1), ORIENTATION (2), BOTH (3)"));
}

v1::CoherencyMeasure ToProto(glyphs::CoherencyMeasure m) {
  switch (m) {
    case glyphs::CoherencyMeasure::kMagnitude: return v1::COHERENCY_MEASURE_MAGNITUDE;
    case glyphs::CoherencyMeasure::kOrientation: return v1::COHERENCY_MEASURE_ORIENTATION;
    case glyphs::CoherencyMeasure::kBoth: break;
  }
  return v1::COHERENCY_MEASURE_BOTH;
}

absl::StatusOr<math::Vec3> Direction(const google::protobuf::RepeatedField<double>& d,
                                     const std::string& field, const math::Vec3& fallback) {
  if (d.empty()) return fallback;
  if (d.size() != 3) {
    return status::InvalidField(field, absl::StrCat("must have 3 entries (x, y, z) or none, got ", d.size()));
  }
  const math::Vec3 v(d[0], d[1], d[2]);
  if (!v.allFinite() || v.norm() == 0) {
    return status::InvalidField(field, "must be finite and non-zero");
  }
  return v;
}

// The layouts the request asks for: the preset's, with each entry's settings over them.
absl::StatusOr<std::vector<glyphs::AttributeLayout>> Layouts(
    const v1::ComputeGlyphsRequest& request, const derived::DerivedFields& fields, int stride,
    const math::Vec3& main_flow) {
  std::vector<glyphs::AttributeLayout> preset;
  if (request.preset() != v1::GLYPH_PRESET_UNSPECIFIED) {
    const char* name = request.preset() == v1::GLYPH_PRESET_BOX        ? "box"
                       : request.preset() == v1::GLYPH_PRESET_MANIFOLD ? "manifold"
                                                                         : nullptr;
    if (name == nullptr) {
      return status::InvalidField("preset", absl::StrCat(int(request.preset()), " is not one of BOX (1), MANIFOLD (2)"));
    }
    ASSIGN_OR_RETURN(preset, glyphs::PresetLayout(name, main_flow, fields, stride));
  }
  ASSIGN_OR_RETURN(const glyphs::CoherencyMeasure measure, FromProto(request.coherency(), "coherency"));
  for (glyphs::AttributeLayout& l : preset) l.measure = measure;
  if (request.attributes().empty()) {
    if (preset.empty()) {
      return status::InvalidField("attributes", "name at least one attribute (with detector and relevance) or a preset");
    }
    return preset;
  }
  std::vector<glyphs::AttributeLayout> out;
  for (int i = 0; i < request.attributes_size(); ++i) {
    const v1::GlyphAttributeLayout& entry = request.attributes(i);
    const std::string field = absl::StrCat("attributes[", i, "]");
    ASSIGN_OR_RETURN(const glyphs::GlyphAttribute attribute,
                     FromProto(entry.attribute(), field + ".attribute"));
    const glyphs::AttributeLayout* base = nullptr;
    for (const glyphs::AttributeLayout& l : preset)
      if (l.attribute == attribute) base = &l;
    if (base == nullptr && (entry.detector().empty() || entry.relevance().points().empty())) {
      return status::InvalidField(field, absl::StrCat("without a preset an attribute needs a detector and a relevance transfer function"));
    }
    glyphs::Detector detector = base ? base->detector : glyphs::Detector{};
    if (!entry.detector().empty()) detector = {entry.detector(), main_flow};
    ASSIGN_OR_RETURN(detector.direction, Direction(entry.direction(), field + ".direction", detector.direction));
    std::optional<glyphs::TransferFunction> relevance;
    if (base) relevance = base->relevance;
    if (!entry.relevance().points().empty()) {
      std::vector<glyphs::ControlPoint> points;
      for (const auto& p : entry.relevance().points()) points.push_back({p.value(), p.opacity()});
      ASSIGN_OR_RETURN(relevance, glyphs::TransferFunction::Make(points, field + ".relevance"));
    } else if (base && !entry.detector().empty() && entry.detector() != base->detector.name) {
      return status::InvalidField(field + ".relevance",
                                  "a detector other than the preset's needs its own transfer function");
    }
    glyphs::CoherencyMeasure entry_measure = measure;
    if (entry.coherency() != v1::COHERENCY_MEASURE_UNSPECIFIED) {
      ASSIGN_OR_RETURN(entry_measure, FromProto(entry.coherency(), field + ".coherency"));
    }
    out.push_back({attribute, detector, *relevance, entry_measure});
  }
  return out;
}

// A stage's clutter: its glyphs drawn as the renderer draws them, as triangles, seen by the
// default camera fitted to the dataset's box (the same view for the three stages).
absl::StatusOr<v1::GlyphClutterStage> Clutter(const std::vector<glyphs::Glyph>& glyphs,
                                              const field::UniformGrid& grid,
                                              const OperationControl* control) {
  v1::GlyphClutterStage out;
  out.set_glyphs(glyphs.size());
  if (glyphs.empty()) return out;
  render::Scene scene;
  AddGlyphSets(glyphs, "glyphs", {}, scene);
  std::vector<mesh::PolyData> meshes;
  for (const render::GlyphSet& set : scene.glyphs) meshes.push_back(render::GlyphSetTriangles(set));
  std::vector<visibility::SceneItem> items;
  for (size_t i = 0; i < meshes.size(); ++i) items.push_back({scene.glyphs[i].name, &meshes[i]});
  ASSIGN_OR_RETURN(const visibility::RayScene rays, visibility::RayScene::Build(items));
  ASSIGN_OR_RETURN(const view::Camera camera,
                   BuildCamera(v1::Camera(), {grid.BoundsMin().cast<float>(), grid.BoundsMax().cast<float>()},
                               kClutterWidth, kClutterHeight));
  ASSIGN_OR_RETURN(const visibility::ViewFigures f,
                   visibility::ComputeViewFigures(rays, camera, kClutterWidth, kClutterHeight, nullptr, control));
  out.set_coverage(f.coverage);
  out.set_depth_complexity_mean(f.depth_complexity_mean);
  // A ray through one closed glyph crosses its surface twice; more means a second glyph.
  double behind = 0;
  for (size_t k = 3; k < f.depth_complexity_histogram.size(); ++k) behind += f.depth_complexity_histogram[k];
  out.set_occluded_fraction(f.coverage > 0 ? behind / f.coverage : 0.0);
  return out;
}

// What the tau-independent stages depend on: the data, the sampling and each attribute's
// detector and transfer function (the grid stage: the attributes only).
std::string ClutterKey(const char* stage, const v1::ComputeGlyphsRequest& request, int stride,
                       const std::vector<glyphs::AttributeLayout>& layouts) {
  std::string key = absl::StrCat(stage, "|", request.dataset(), "|", request.time_step(), "|", stride);
  for (const glyphs::AttributeLayout& l : layouts) {
    absl::StrAppend(&key, "|", glyphs::GlyphAttributeName(l.attribute));
    if (std::string(stage) == "grid") continue;
    absl::StrAppend(&key, ":", l.detector.name, ":", l.detector.direction.x(), ",", l.detector.direction.y(), ",",
                    l.detector.direction.z());
    for (const glyphs::ControlPoint& p : l.relevance.points()) absl::StrAppend(&key, ":", p.value, "=", p.opacity);
  }
  return key;
}

}  // namespace

grpc::Status ClearFlowServiceImpl::ComputeGlyphs(grpc::ServerContext* context,
                                                 const v1::ComputeGlyphsRequest* request,
                                                 v1::ComputeGlyphsResponse* response) {
  return Serve(context, {"ComputeGlyphs", request->session(), request->dataset()}, response,
               [&](Call& call) { return HandleGlyphs(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleGlyphs(const v1::ComputeGlyphsRequest& request,
                                                v1::ComputeGlyphsResponse& response, Call* call) {
  const auto start = Clock::now();
  const double threshold = request.has_threshold() ? request.threshold() : kDefaultThreshold;
  if (!(threshold >= 0 && threshold <= 1)) {
    return status::InvalidField("threshold", absl::StrCat("the coherency threshold must lie in [0, 1], got ", request.threshold()));
  }
  if (request.stride() > kMaxStride) {
    return status::InvalidField("stride", absl::StrCat("must be in [1, ", kMaxStride, "] (0 = automatic), got ", request.stride()));
  }
  const int max_radius = request.max_radius() == 0 ? kDefaultMaxRadius : int(std::min<uint32_t>(request.max_radius(), uint32_t{1} << 30));
  ASSIGN_OR_RETURN(const math::Vec3 main_flow, Direction(request.main_flow(), "main_flow", math::Vec3::UnitX()));
  if (!request.session().empty()) RETURN_IF_ERROR(sessions_.Get(request.session()).status());
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.1));
  ASSIGN_OR_RETURN(auto fields, registry_.Derived(request.dataset(), request.time_step()));
  const field::UniformGrid& grid = fields->snapshot()->grid;
  const int stride = request.stride() == 0 ? glyphs::DefaultStride(grid.Dims()) : int(request.stride());

  RETURN_IF_ERROR(Stage(call, "layout", 0.1, request.clutter() ? 0.4 : 0.9));
  glyphs::GlyphLayoutParams params;
  ASSIGN_OR_RETURN(params.attributes, Layouts(request, *fields, stride, main_flow));
  params.threshold = threshold;
  params.stride = stride;
  params.max_radius = max_radius;
  ASSIGN_OR_RETURN(const glyphs::GlyphLayout layout, glyphs::ComputeGlyphLayout(*fields, params));

  if (request.clutter()) {
    RETURN_IF_ERROR(Stage(call, "clutter", 0.4, 0.9));
    v1::GlyphClutter* clutter = response.mutable_clutter();
    // The regular grid of every sample (relevance 1 everywhere) and relevance alone do not depend
    // on tau: measured once per data, sampling and transfer functions (glyph_clutter_cache.h).
    const std::string grid_key = ClutterKey("grid", request, stride, params.attributes);
    if (auto cached = glyph_clutter_.Find(grid_key)) {
      *clutter->mutable_grid() = *cached;
    } else {
      glyphs::GlyphLayoutParams grid_params = params;
      grid_params.threshold = 1;
      for (glyphs::AttributeLayout& a : grid_params.attributes) {
        a.relevance = *glyphs::TransferFunction::Make({{0, 1}}, "grid");
        a.detector = {"velocity_magnitude"};
      }
      ASSIGN_OR_RETURN(const glyphs::GlyphLayout all, glyphs::ComputeGlyphLayout(*fields, grid_params));
      ASSIGN_OR_RETURN(*clutter->mutable_grid(), Clutter(all.glyphs, grid, ControlOf(call)));
      glyph_clutter_.Put(grid_key, clutter->grid());
    }
    const std::string relevance_key = ClutterKey("relevance", request, stride, params.attributes);
    if (auto cached = glyph_clutter_.Find(relevance_key)) {
      *clutter->mutable_relevance() = *cached;
    } else {
      glyphs::GlyphLayoutParams relevant_params = params;
      relevant_params.threshold = 1;
      ASSIGN_OR_RETURN(const glyphs::GlyphLayout relevant, glyphs::ComputeGlyphLayout(*fields, relevant_params));
      ASSIGN_OR_RETURN(*clutter->mutable_relevance(), Clutter(relevant.glyphs, grid, ControlOf(call)));
      glyph_clutter_.Put(relevance_key, clutter->relevance());
    }
    ASSIGN_OR_RETURN(*clutter->mutable_pruned(), Clutter(layout.glyphs, grid, ControlOf(call)));
  }

  RETURN_IF_ERROR(Stage(call, "encode", 0.9, 1));
  mesh::PolyData poly = glyphs::GlyphPolyData(layout.glyphs);
  if (request.session().empty() || !request.omit_geometry()) response.set_vtp(io::VtpBytes(poly));
  ASSIGN_OR_RETURN(std::string object, MaybeStore(request.session(), "glyphs", request.dataset(), std::move(poly)));
  response.set_object(object);
  response.set_glyphs(layout.glyphs.size());
  for (size_t a = 0; a < layout.attributes.size(); ++a) {
    const glyphs::AttributeSummary& s = layout.attributes[a];
    const glyphs::AttributeLayout& spec = params.attributes[a];
    v1::GlyphAttributeSummary* out = response.add_attributes();
    out->set_attribute(ToProto(s.attribute));
    out->set_samples(s.samples);
    out->set_relevant(s.relevant);
    out->set_glyphs(s.glyphs);
    out->set_covered_samples(s.covered_samples);
    out->set_detector(spec.detector.name);
    for (const glyphs::ControlPoint& p : spec.relevance.points()) {
      v1::TransferFunctionPoint* q = out->mutable_relevance()->add_points();
      q->set_value(p.value);
      q->set_opacity(p.opacity);
    }
    out->set_coherency(ToProto(spec.measure));
    out->set_seconds(s.seconds);
  }
  response.set_threshold(threshold);
  response.set_stride(uint32_t(stride));
  response.set_seconds(SecondsSince(start));
  return absl::OkStatus();
}

}  // namespace clearflow::server
