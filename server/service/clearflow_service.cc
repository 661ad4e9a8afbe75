#include "server/service/clearflow_service.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "common/derived/attributes.h"
#include "common/derived/derived_fields.h"
#include "common/derived/scalar_stats.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/dataset/dataset_name.h"
#include "server/service/enum_convert.h"
#include "server/service/guarded.h"
#include "server/service/page_token.h"

namespace clearflow::server {
namespace {

v1::ArrayKind ToProto(field::ArrayKind kind) {
  switch (kind) {
    case field::ArrayKind::kScalar: return v1::ARRAY_KIND_SCALAR;
    case field::ArrayKind::kVector: return v1::ARRAY_KIND_VECTOR;
    case field::ArrayKind::kTensor: return v1::ARRAY_KIND_TENSOR;
  }
  return v1::ARRAY_KIND_UNSPECIFIED;
}

void ToProto(const field::Extent& extent, v1::Extent& out) {
  for (int a = 0; a < 3; ++a) {
    out.add_lo(extent.lo[a]);
    out.add_hi(extent.hi[a]);
  }
}

// Range of the value (scalars), magnitude (vectors) or Frobenius norm (tensors) over valid
// points; over all points for the mask array itself, whose range would otherwise be [1, 1].
void ArrayRange(const field::Snapshot& snapshot, const field::PointArray& array, double& lo,
                double& hi) {
  const bool all_points = array.name == field::kValidArrayName;
  lo = INFINITY;
  hi = -INFINITY;
  const int nc = array.components();
  const int64_t n = array.NumTuples();
  for (int64_t p = 0; p < n; ++p) {
    if (!all_points && !snapshot.IsValid(p)) continue;
    const float* t = array.Tuple(p);
    double v;
    if (nc == 1) {
      v = t[0];
    } else {
      double s = 0;
      for (int c = 0; c < nc; ++c) s += double(t[c]) * t[c];
      v = std::sqrt(s);
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) lo = hi = 0;  // no valid point
}

constexpr std::string_view kDatasetsList = "datasets";

// Where the page after dataset `after` starts in the listing (builtin datasets, then files in
// path order). A file named by a token may have been removed since: the page starts at the
// first file after it in path order, so nothing repeats or is skipped.
absl::StatusOr<size_t> DatasetPageStart(const std::vector<DatasetEntry>& entries,
                                        const std::string& after) {
  if (after.empty()) return 0;
  const auto is_builtin = [](const DatasetEntry& e) { return e.format == "builtin"; };
  if (IsBuiltinName(after)) {
    for (size_t i = 0; i < entries.size(); ++i)
      if (is_builtin(entries[i]) && entries[i].name == after) return i + 1;
    return status::InvalidField("page_token", "names no dataset of this server");
  }
  const std::filesystem::path last(after);
  for (size_t i = 0; i < entries.size(); ++i)
    if (!is_builtin(entries[i]) && std::filesystem::path(entries[i].name) > last) return i;
  return entries.size();
}

}  // namespace

grpc::Status ClearFlowServiceImpl::ListDatasets(grpc::ServerContext* context,
                                                const v1::ListDatasetsRequest* request,
                                                v1::ListDatasetsResponse* response) {
  return Serve(context, {"ListDatasets", "", ""}, response, [&](Call&) -> absl::Status {
    ASSIGN_OR_RETURN(const int page_size, PageSize(request->page_size()));
    ASSIGN_OR_RETURN(const std::string after,
                     DecodePageToken(request->page_token(), kDatasetsList));
    const std::vector<DatasetEntry> entries = registry_.List();
    ASSIGN_OR_RETURN(const size_t begin, DatasetPageStart(entries, after));
    const size_t end = std::min(entries.size(), begin + size_t(page_size));
    for (size_t i = begin; i < end; ++i) {
      const DatasetEntry& e = entries[i];
      v1::DatasetSummary* s = response->add_datasets();
      s->set_name(e.name);
      s->set_format(DatasetFormatFromName(e.format));
      s->set_description(e.description);
      s->set_file_bytes(e.file_bytes);
    }
    if (end < entries.size())
      response->set_next_page_token(EncodePageToken(kDatasetsList, entries[end - 1].name));
    return absl::OkStatus();
  });
}

grpc::Status ClearFlowServiceImpl::GetDataset(grpc::ServerContext* context,
                                              const v1::GetDatasetRequest* request,
                                              v1::Dataset* response) {
  return Serve(context, {"GetDataset", "", request->name()}, response,
               [&](Call& call) { return HandleGetDataset(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleGetDataset(const v1::GetDatasetRequest& request,
                                                    v1::Dataset& response, Call* call) {
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.9));
  ASSIGN_OR_RETURN(auto series, status::NameField(registry_.Open(request.name()), "name"));
  ASSIGN_OR_RETURN(std::string format, status::NameField(registry_.Format(request.name()), "name"));
  ASSIGN_OR_RETURN(auto first, series->Load(0));
  RETURN_IF_ERROR(Stage(call, "describe", 0.9, 1));
  const field::UniformGrid& grid = first->grid;
  response.set_name(request.name());
  response.set_format(DatasetFormatFromName(format));
  const math::Index3 dims = grid.Dims();
  const math::Vec3 lo = grid.BoundsMin(), hi = grid.BoundsMax();
  for (int a = 0; a < 3; ++a) {
    response.add_dims(dims[a]);
    response.add_origin(lo[a]);
    response.add_spacing(grid.spacing[a]);
    response.add_bounds_min(lo[a]);
    response.add_bounds_max(hi[a]);
  }
  ToProto(grid.extent, *response.mutable_extent());
  ToProto(grid.whole_extent, *response.mutable_whole_extent());
  response.set_ghost_layers(grid.ghost_layers);
  for (const field::PointArray& array : first->arrays) {
    v1::ArrayInfo* info = response.add_arrays();
    info->set_name(array.name);
    info->set_kind(ToProto(array.kind));
    info->set_components(array.components());
    double amin, amax;
    ArrayRange(*first, array, amin, amax);
    info->set_min(amin);
    info->set_max(amax);
  }
  for (size_t s = 0; s < series->NumSteps(); ++s) response.add_times(series->Time(s));
  response.set_num_points(grid.NumPoints());
  int64_t valid = grid.NumPoints();
  if (first->HasMask()) valid = std::count(first->valid.begin(), first->valid.end(), uint8_t{1});
  response.set_valid_points(valid);
  response.set_nonfinite_points(first->nonfinite_points);
  for (int a = 0; a < derived::kNumAttributes; ++a) {
    const auto attribute = static_cast<derived::Attribute>(a);
    if (derived::AttributeKind(attribute) == field::ArrayKind::kScalar)
      response.add_attributes(std::string(derived::AttributeName(attribute)));
  }
  return absl::OkStatus();
}

grpc::Status ClearFlowServiceImpl::ComputeAttributeStats(
    grpc::ServerContext* context, const v1::ComputeAttributeStatsRequest* request,
    v1::AttributeStats* response) {
  return Serve(context, {"ComputeAttributeStats", "", request->dataset()}, response,
               [&](Call& call) { return HandleStats(*request, *response, &call); });
}

absl::Status ClearFlowServiceImpl::HandleStats(const v1::ComputeAttributeStatsRequest& request,
                                               v1::AttributeStats& response, Call* call) {
  if (request.attribute().empty())
    return status::InvalidField("attribute", "is required (e.g. 'q')");
  ASSIGN_OR_RETURN(derived::Attribute attribute, derived::AttributeFromName(request.attribute()));
  if (derived::AttributeKind(attribute) != field::ArrayKind::kScalar)
    return status::InvalidField("attribute", "is not a scalar; statistics need a scalar",
                                absl::StrCat("attribute '", request.attribute(),
                                             "' is not a scalar; statistics need a scalar"));
  const auto start = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.3));
  ASSIGN_OR_RETURN(
      auto fields,
      status::NameField(registry_.Derived(request.dataset(), request.time_step()), "dataset"));
  RETURN_IF_ERROR(Stage(call, "derive", 0.3, 0.9));
  ASSIGN_OR_RETURN(auto values, registry_.Attribute(fields, attribute));
  RETURN_IF_ERROR(Stage(call, "stats", 0.9, 1));
  const field::Snapshot& snapshot = *fields->snapshot();
  const derived::ScalarStats stats = derived::ComputeScalarStats(*values, snapshot.valid);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  response.set_dataset(request.dataset());
  response.set_attribute(request.attribute());
  response.set_time_step(request.time_step());
  response.set_time(snapshot.time);
  response.set_count(stats.count);
  response.set_min(stats.min);
  response.set_max(stats.max);
  response.set_mean(stats.mean);
  response.set_stddev(stats.stddev);
  response.set_compute_seconds(seconds);
  return absl::OkStatus();
}

}  // namespace clearflow::server
