#include "server/service/enum_convert.h"

#include <utility>

namespace clearflow::server {
namespace {

template <typename Enum, size_t N>
Enum Lookup(const std::pair<std::string_view, Enum> (&table)[N], std::string_view name,
            Enum unknown) {
  for (const auto& [known, value] : table)
    if (known == name) return value;
  return unknown;
}

}  // namespace

v1::TerminationReason ToProto(integrate::Termination termination) {
  switch (termination) {
    case integrate::Termination::kNone: return v1::TERMINATION_REASON_UNSPECIFIED;
    case integrate::Termination::kOutOfDomain: return v1::TERMINATION_REASON_OUT_OF_DOMAIN;
    case integrate::Termination::kInvalidRegion: return v1::TERMINATION_REASON_INVALID_REGION;
    case integrate::Termination::kStagnation: return v1::TERMINATION_REASON_STAGNATION;
    case integrate::Termination::kMaxTime: return v1::TERMINATION_REASON_MAX_TIME;
    case integrate::Termination::kMaxLength: return v1::TERMINATION_REASON_MAX_LENGTH;
    case integrate::Termination::kMaxSteps: return v1::TERMINATION_REASON_MAX_STEPS;
    case integrate::Termination::kEndOfData: return v1::TERMINATION_REASON_END_OF_DATA;
  }
  return v1::TERMINATION_REASON_UNSPECIFIED;
}

v1::ObjectKind ObjectKindFromName(std::string_view kind) {
  static constexpr std::pair<std::string_view, v1::ObjectKind> kKinds[] = {
      {"streamlines", v1::OBJECT_KIND_STREAMLINES},
      {"stream_surface", v1::OBJECT_KIND_STREAM_SURFACE},
      {"pathlines", v1::OBJECT_KIND_PATHLINES},
      {"path_surface", v1::OBJECT_KIND_PATH_SURFACE},
      {"streaklines", v1::OBJECT_KIND_STREAKLINES},
      {"timelines", v1::OBJECT_KIND_TIMELINES},
      {"streak_surface", v1::OBJECT_KIND_STREAK_SURFACE},
      {"time_surface", v1::OBJECT_KIND_TIME_SURFACE},
      {"imported", v1::OBJECT_KIND_IMPORTED},
      {"glyphs", v1::OBJECT_KIND_GLYPHS},
      {"reformed_surface", v1::OBJECT_KIND_REFORMED_SURFACE},
      {"tensor_lines", v1::OBJECT_KIND_TENSOR_LINES},
      {"stack", v1::OBJECT_KIND_STACK},
      {"statistics", v1::OBJECT_KIND_STATISTICS},
      {"split_piece", v1::OBJECT_KIND_SPLIT_PIECE},
      {"cut_curve", v1::OBJECT_KIND_CUT_CURVE},
      {"seed_curve", v1::OBJECT_KIND_SEED_CURVE},
      {"seeding_plane", v1::OBJECT_KIND_SEEDING_PLANE},
  };
  return Lookup(kKinds, kind, v1::OBJECT_KIND_UNSPECIFIED);
}

v1::DatasetFormat DatasetFormatFromName(std::string_view format) {
  static constexpr std::pair<std::string_view, v1::DatasetFormat> kFormats[] = {
      {"builtin", v1::DATASET_FORMAT_BUILTIN}, {"vtk-legacy", v1::DATASET_FORMAT_VTK_LEGACY},
      {"vti", v1::DATASET_FORMAT_VTI},         {"pvd", v1::DATASET_FORMAT_PVD},
      {"nrrd", v1::DATASET_FORMAT_NRRD},
  };
  return Lookup(kFormats, format, v1::DATASET_FORMAT_UNSPECIFIED);
}

v1::OperationStage OperationStageFromName(std::string_view stage) {
  static constexpr std::pair<std::string_view, v1::OperationStage> kStages[] = {
      {"queued", v1::OPERATION_STAGE_QUEUED},
      {"load", v1::OPERATION_STAGE_LOAD},
      {"describe", v1::OPERATION_STAGE_DESCRIBE},
      {"derive", v1::OPERATION_STAGE_DERIVE},
      {"stats", v1::OPERATION_STAGE_STATS},
      {"trace", v1::OPERATION_STAGE_TRACE},
      {"advance fronts", v1::OPERATION_STAGE_ADVANCE_FRONTS},
      {"scene", v1::OPERATION_STAGE_SCENE},
      {"render", v1::OPERATION_STAGE_RENDER},
      {"encode", v1::OPERATION_STAGE_ENCODE},
      {"store", v1::OPERATION_STAGE_STORE},
      {"send", v1::OPERATION_STAGE_SEND},
  };
  return Lookup(kStages, stage, v1::OPERATION_STAGE_UNSPECIFIED);
}

}  // namespace clearflow::server
