#include "client/cpp/cli/api_names.h"

namespace clearflow::cli {

std::string TerminationName(v1::TerminationReason reason) {
  switch (reason) {
    case v1::TERMINATION_REASON_UNSPECIFIED: return "";
    case v1::TERMINATION_REASON_OUT_OF_DOMAIN: return "out_of_domain";
    case v1::TERMINATION_REASON_INVALID_REGION: return "invalid_region";
    case v1::TERMINATION_REASON_STAGNATION: return "stagnation";
    case v1::TERMINATION_REASON_MAX_TIME: return "max_time";
    case v1::TERMINATION_REASON_MAX_LENGTH: return "max_length";
    case v1::TERMINATION_REASON_MAX_STEPS: return "max_steps";
    case v1::TERMINATION_REASON_END_OF_DATA: return "end_of_data";
    default: return "unknown";
  }
}

std::string ObjectKindName(v1::ObjectKind kind) {
  switch (kind) {
    case v1::OBJECT_KIND_UNSPECIFIED: return "";
    case v1::OBJECT_KIND_STREAMLINES: return "streamlines";
    case v1::OBJECT_KIND_STREAM_SURFACE: return "stream_surface";
    case v1::OBJECT_KIND_PATHLINES: return "pathlines";
    case v1::OBJECT_KIND_PATH_SURFACE: return "path_surface";
    case v1::OBJECT_KIND_STREAKLINES: return "streaklines";
    case v1::OBJECT_KIND_TIMELINES: return "timelines";
    case v1::OBJECT_KIND_STREAK_SURFACE: return "streak_surface";
    case v1::OBJECT_KIND_TIME_SURFACE: return "time_surface";
    case v1::OBJECT_KIND_IMPORTED: return "imported";
    case v1::OBJECT_KIND_GLYPHS: return "glyphs";
    case v1::OBJECT_KIND_REFORMED_SURFACE: return "reformed_surface";
    case v1::OBJECT_KIND_TENSOR_LINES: return "tensor_lines";
    case v1::OBJECT_KIND_STACK: return "stack";
    case v1::OBJECT_KIND_STATISTICS: return "statistics";
    case v1::OBJECT_KIND_SPLIT_PIECE: return "split_piece";
    case v1::OBJECT_KIND_CUT_CURVE: return "cut_curve";
    case v1::OBJECT_KIND_SEED_CURVE: return "seed_curve";
    case v1::OBJECT_KIND_SEEDING_PLANE: return "seeding_plane";
    default: return "unknown";
  }
}

std::string DatasetFormatName(v1::DatasetFormat format) {
  switch (format) {
    case v1::DATASET_FORMAT_UNSPECIFIED: return "";
    case v1::DATASET_FORMAT_BUILTIN: return "builtin";
    case v1::DATASET_FORMAT_VTK_LEGACY: return "vtk-legacy";
    case v1::DATASET_FORMAT_VTI: return "vti";
    case v1::DATASET_FORMAT_PVD: return "pvd";
    case v1::DATASET_FORMAT_NRRD: return "nrrd";
    default: return "unknown";
  }
}

std::string OperationStageName(v1::OperationStage stage) {
  switch (stage) {
    case v1::OPERATION_STAGE_UNSPECIFIED: return "";
    case v1::OPERATION_STAGE_QUEUED: return "queued";
    case v1::OPERATION_STAGE_LOAD: return "load";
    case v1::OPERATION_STAGE_DESCRIBE: return "describe";
    case v1::OPERATION_STAGE_DERIVE: return "derive";
    case v1::OPERATION_STAGE_STATS: return "stats";
    case v1::OPERATION_STAGE_TRACE: return "trace";
    case v1::OPERATION_STAGE_ADVANCE_FRONTS: return "advance fronts";
    case v1::OPERATION_STAGE_SCENE: return "scene";
    case v1::OPERATION_STAGE_RENDER: return "render";
    case v1::OPERATION_STAGE_ENCODE: return "encode";
    case v1::OPERATION_STAGE_STORE: return "store";
    case v1::OPERATION_STAGE_SEND: return "send";
    default: return "unknown";
  }
}

std::string ArrayKindName(v1::ArrayKind kind) {
  switch (kind) {
    case v1::ARRAY_KIND_SCALAR: return "scalar";
    case v1::ARRAY_KIND_VECTOR: return "vector";
    case v1::ARRAY_KIND_TENSOR: return "tensor";
    default: return "unknown";
  }
}

std::string GlyphAttributeName(v1::GlyphAttribute attribute) {
  switch (attribute) {
    case v1::GLYPH_ATTRIBUTE_VELOCITY: return "velocity";
    case v1::GLYPH_ATTRIBUTE_VORTICITY: return "vorticity";
    case v1::GLYPH_ATTRIBUTE_STRAIN: return "strain";
    default: return "unspecified";
  }
}

std::string CoherencyMeasureName(v1::CoherencyMeasure measure) {
  switch (measure) {
    case v1::COHERENCY_MEASURE_MAGNITUDE: return "magnitude";
    case v1::COHERENCY_MEASURE_ORIENTATION: return "orientation";
    default: return "both";
  }
}

}  // namespace clearflow::cli
