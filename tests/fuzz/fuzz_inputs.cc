#include "tests/fuzz/fuzz_inputs.h"

#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"

#include "client/cpp/cli/seeds_csv.h"
#include "client/cpp/cli/steps_file.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "common/io/dataset_reader.h"
#include "common/io/nrrd_reader.h"
#include "common/io/vti_reader.h"
#include "common/io/vtk_legacy_reader.h"
#include "common/io/vtp_reader.h"
#include "common/mesh/poly_data.h"
#include "server/service/request_checks.h"
#include "tests/fuzz/scratch_root.h"

namespace clearflow::fuzz {

absl::Status FuzzVtkLegacy(absl::string_view bytes) {
  return io::ParseVtkLegacy(bytes, "fuzz.vtk").status();
}

absl::Status FuzzVti(absl::string_view bytes) { return io::ParseVti(bytes, "fuzz.vti").status(); }

absl::Status FuzzPvd(absl::string_view bytes) {
  const ScratchRoot& root = ScratchRoot::Get();
  io::OpenDatasetOptions options;
  options.scope = root.scope();
  options.cache_budget_bytes = size_t{64} << 20;
  return io::OpenDataset(root.Write("fuzz.pvd", bytes), options).status();
}

absl::Status FuzzNrrdAttached(absl::string_view bytes) {
  const ScratchRoot& root = ScratchRoot::Get();
  return io::ReadNrrd(root.Write("fuzz.nrrd", bytes), root.scope()).status();
}

absl::Status FuzzNrrdDetached(absl::string_view bytes) {
  const ScratchRoot& root = ScratchRoot::Get();
  return io::ReadNrrd(root.Write("fuzz.nhdr", bytes), root.scope()).status();
}

namespace {

// What the renderer and the session store index by without checking again: an accepted .vtp
// must hold to it, else a later draw reads out of bounds. A broken invariant is an Internal
// status, which IsCleanStatus counts as a finding.
absl::Status CheckPolyDataShape(const mesh::PolyData& poly) {
  const auto broken = [](absl::string_view what) {
    return absl::InternalError(absl::StrCat("ParseVtp accepted a PolyData whose ", what));
  };
  const std::vector<int64_t>& offsets = poly.line_offsets;
  if (offsets.empty() || offsets.front() != 0 ||
      offsets.back() != int64_t(poly.line_connectivity.size()))
    return broken("line offsets do not span the connectivity");
  for (size_t l = 1; l < offsets.size(); ++l)
    if (offsets[l] < offsets[l - 1]) return broken("line offsets decrease");
  for (int64_t p : poly.line_connectivity)
    if (p < 0 || p >= poly.NumPoints()) return broken("line connectivity leaves the points");
  for (const auto& t : poly.triangles)
    for (int64_t p : t)
      if (p < 0 || p >= poly.NumPoints()) return broken("triangles leave the points");
  const size_t cells = size_t(poly.NumLines()) + poly.triangles.size();
  for (const mesh::DataArray& a : poly.point_data)
    if (a.components < 1 || a.values.size() != size_t(a.components) * poly.points.size())
      return broken(absl::StrCat("point array '", a.name, "' is not one tuple per point"));
  for (const mesh::DataArray& a : poly.cell_data)
    if (a.components < 1 || a.values.size() != size_t(a.components) * cells)
      return broken(absl::StrCat("cell array '", a.name, "' is not one tuple per cell"));
  return absl::OkStatus();
}

}  // namespace

absl::Status FuzzVtpImport(absl::string_view bytes) {
  absl::StatusOr<mesh::PolyData> poly = io::ParseVtp(bytes, "ImportObjectRequest.vtp");
  if (!poly.ok()) return poly.status();
  return CheckPolyDataShape(*poly);
}

absl::Status FuzzSeedsCsv(absl::string_view bytes) {
  google::protobuf::RepeatedPtrField<v1::Vec3> seeds;
  return cli::ParseSeedsCsv(bytes, "fuzz.csv", &seeds);
}

absl::Status FuzzStepsFile(absl::string_view bytes) {
  v1::RenderItem fixed;
  fixed.set_object("s/streamlines");
  return cli::ParseSteps(bytes, "fuzz.steps", cli::StepsOptions(), {fixed}).status();
}

absl::Status FuzzStreamlinesRequest(absl::string_view bytes) {
  v1::ComputeStreamlinesRequest request;
  if (!request.ParseFromArray(bytes.data(), int(bytes.size()))) return absl::OkStatus();
  return server::CheckStreamlinesRequest(request).status();
}

absl::Status FuzzRenderRequest(absl::string_view bytes) {
  v1::RenderRequest request;
  if (!request.ParseFromArray(bytes.data(), int(bytes.size()))) return absl::OkStatus();
  return server::CheckRenderRequest(request).status();
}

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"vtk_legacy", FuzzVtkLegacy},
      {"vti", FuzzVti},
      {"pvd", FuzzPvd},
      {"nrrd_attached", FuzzNrrdAttached},
      {"nrrd_detached", FuzzNrrdDetached},
      {"vtp_import", FuzzVtpImport},
      {"seeds_csv", FuzzSeedsCsv},
      {"steps_file", FuzzStepsFile},
      {"streamlines_request", FuzzStreamlinesRequest},
      {"render_request", FuzzRenderRequest},
  };
  return targets;
}

bool IsCleanStatus(const absl::Status& status) {
  if (status.ok()) return true;
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kResourceExhausted:
    case absl::StatusCode::kOutOfRange:
    case absl::StatusCode::kNotFound:
      return !status.message().empty();
    default:
      return false;
  }
}

}  // namespace clearflow::fuzz
