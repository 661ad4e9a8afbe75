// One entry function per fuzz target: the bytes go through a reader, a CLI parser or a
// request check exactly as the product feeds them. The libFuzzer targets (fuzz_target.cc) and
// the replay test of tests/fuzz/regressions/ (fuzz_replay_test.cc, in the normal build) call
// these same functions, so every finding stays a regression test without libFuzzer.
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace clearflow::fuzz {

using FuzzEntry = absl::Status (*)(absl::string_view bytes);

struct FuzzTarget {
  const char* name;  // tests/fuzz/{corpus,regressions}/<name>/, fuzz_<name> binary
  FuzzEntry entry;
};

// VTK legacy (.vtk) bytes through ParseVtkLegacy.
absl::Status FuzzVtkLegacy(absl::string_view bytes);
// VTK XML ImageData (.vti) bytes through ParseVti.
absl::Status FuzzVti(absl::string_view bytes);
// A .pvd in the scratch root opened as the server opens a dataset (OpenDataset, confined; its
// first step read), steps step_0.vti and step_1.vti beside it.
absl::Status FuzzPvd(absl::string_view bytes);
// An attached .nrrd in the scratch root through ReadNrrd (confined).
absl::Status FuzzNrrdAttached(absl::string_view bytes);
// A detached .nhdr header in the scratch root through ReadNrrd (confined); data.raw and
// data.raw.gz lie beside it.
absl::Status FuzzNrrdDetached(absl::string_view bytes);
// .vtp bytes through ParseVtp, as ImportObject takes them; an accepted PolyData must be
// consistent (offsets span the connectivity, indices in range, one tuple per point / cell).
absl::Status FuzzVtpImport(absl::string_view bytes);
// A seeds CSV through the CLI's ParseSeedsCsv.
absl::Status FuzzSeedsCsv(absl::string_view bytes);
// An interactive steps file through the CLI's ParseSteps (one --item as the fixed scene).
absl::Status FuzzStepsFile(absl::string_view bytes);
// A serialized ComputeStreamlinesRequest through CheckStreamlinesRequest (bytes that do not
// parse are skipped: OK).
absl::Status FuzzStreamlinesRequest(absl::string_view bytes);
// A serialized RenderRequest through CheckRenderRequest (unparsable bytes: OK).
absl::Status FuzzRenderRequest(absl::string_view bytes);

// Every target, in the order above.
const std::vector<FuzzTarget>& FuzzTargets();

// A reader's answer to bad bytes is clean when it is OK, or one of the codes a client is told
// for a bad input (InvalidArgument, ResourceExhausted past a limit, OutOfRange, NotFound for a
// reference to a missing file) with a message. Anything else (Internal, DataLoss, Unknown, an
// empty message) is a finding, as a crash is.
bool IsCleanStatus(const absl::Status& status);

}  // namespace clearflow::fuzz
