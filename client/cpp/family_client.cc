// ClearFlowClient's calls for path lines, path surfaces and the families.
#include "client/cpp/clearflow_client.h"

namespace clearflow::client {

using Stub = v1::ClearFlowService::Stub;

absl::StatusOr<v1::ComputeStreamlinesResponse> ClearFlowClient::ComputePathlines(
    const v1::ComputePathlinesRequest& request) {
  return Unary<v1::ComputePathlinesRequest, v1::ComputeStreamlinesResponse>(
      &Stub::ComputePathlines, request);
}

absl::StatusOr<v1::ComputeStreamSurfaceResponse> ClearFlowClient::ComputePathSurface(
    const v1::ComputePathSurfaceRequest& request) {
  return Unary<v1::ComputePathSurfaceRequest, v1::ComputeStreamSurfaceResponse>(
      &Stub::ComputePathSurface, request);
}

absl::StatusOr<v1::ComputeFamilyResponse> ClearFlowClient::ComputeStreaklines(
    const v1::ComputeStreaklinesRequest& request) {
  return Unary<v1::ComputeStreaklinesRequest, v1::ComputeFamilyResponse>(
      &Stub::ComputeStreaklines, request);
}

absl::StatusOr<v1::ComputeFamilyResponse> ClearFlowClient::ComputeTimelines(
    const v1::ComputeTimelinesRequest& request) {
  return Unary<v1::ComputeTimelinesRequest, v1::ComputeFamilyResponse>(&Stub::ComputeTimelines,
                                                                       request);
}

absl::StatusOr<v1::ComputeFamilyResponse> ClearFlowClient::ComputeStreakSurfaces(
    const v1::ComputeStreakSurfacesRequest& request) {
  return Unary<v1::ComputeStreakSurfacesRequest, v1::ComputeFamilyResponse>(
      &Stub::ComputeStreakSurfaces, request);
}

absl::StatusOr<v1::ComputeFamilyResponse> ClearFlowClient::ComputeTimeSurfaces(
    const v1::ComputeTimeSurfacesRequest& request) {
  return Unary<v1::ComputeTimeSurfacesRequest, v1::ComputeFamilyResponse>(
      &Stub::ComputeTimeSurfaces, request);
}

}  // namespace clearflow::client
