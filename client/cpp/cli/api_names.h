// The API's enums as the lowercase names the CLI has always printed (--json values and plain
// output stay as they were when the API sent strings): "out_of_domain", "stream_surface",
// "vtk-legacy", "advance fronts".
#pragma once

#include <string>

#include "clearflow/v1/clearflow_service.pb.h"

namespace clearflow::cli {

// "" for UNSPECIFIED (and for a value newer than this CLI, "unknown").
std::string TerminationName(v1::TerminationReason reason);
std::string ObjectKindName(v1::ObjectKind kind);
std::string DatasetFormatName(v1::DatasetFormat format);
std::string OperationStageName(v1::OperationStage stage);
std::string ArrayKindName(v1::ArrayKind kind);
// "velocity", "vorticity", "strain"; "unspecified" for UNSPECIFIED.
std::string GlyphAttributeName(v1::GlyphAttribute attribute);
// "magnitude", "orientation", "both" (UNSPECIFIED means both).
std::string CoherencyMeasureName(v1::CoherencyMeasure measure);

}  // namespace clearflow::cli
