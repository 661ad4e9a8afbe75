// The API's closed sets (termination reason, object kind, dataset format, operation stage) as
// proto enums, converted from the server's own names in this one place.
#pragma once

#include <string_view>

#include "clearflow/v1/clearflow_service.pb.h"
#include "common/integrate/integrator_params.h"

namespace clearflow::server {

// kNone (never sent) maps to UNSPECIFIED.
v1::TerminationReason ToProto(integrate::Termination termination);
// The session store's kind ("streamlines", "stream_surface", ...); UNSPECIFIED when unknown.
v1::ObjectKind ObjectKindFromName(std::string_view kind);
// The registry's format ("builtin", "vtk-legacy", "vti", "pvd", "nrrd"); UNSPECIFIED when
// unknown.
v1::DatasetFormat DatasetFormatFromName(std::string_view format);
// A stage name of Call::Stage ("queued", "load", "advance fronts", ...); UNSPECIFIED for ""
// (no stage yet) and for a name the enum lacks.
v1::OperationStage OperationStageFromName(std::string_view stage);

}  // namespace clearflow::server
