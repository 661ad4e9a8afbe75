// ExportField: one time step plus derived attributes as a .vti file, streamed in chunks.
#include <algorithm>

#include "absl/strings/str_cat.h"
#include "common/derived/attributes.h"
#include "common/io/vti_writer.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"

namespace clearflow::server {
grpc::Status ClearFlowServiceImpl::ExportField(grpc::ServerContext* context,
                                               const v1::ExportFieldRequest* request,
                                               grpc::ServerWriter<v1::FileChunk>* writer) {
  return Serve(context, {"ExportField", "", request->dataset()}, nullptr,
               [&](Call& call) { return HandleExportField(*request, *writer, &call); });
}

absl::Status ClearFlowServiceImpl::HandleExportField(const v1::ExportFieldRequest& request,
                                                     grpc::ServerWriter<v1::FileChunk>& writer,
                                                     Call* call) {
  std::vector<derived::Attribute> attributes;
  for (int i = 0; i < request.attributes_size(); ++i) {
    auto attribute = derived::AttributeFromName(std::string_view(request.attributes(i)));
    if (!attribute.ok())
      return absl::Status(attribute.status().code(),
                          absl::StrCat("attributes[", i, "]: ", attribute.status().message()));
    attributes.push_back(*attribute);
  }
  if (request.omit_source_arrays() && attributes.empty())
    return absl::InvalidArgumentError(
        "omit_source_arrays needs at least one entry in attributes, or the file would be empty");
  RETURN_IF_ERROR(Stage(call, "load", 0, 0.2));
  ASSIGN_OR_RETURN(
      auto fields,
      status::NameField(registry_.Derived(request.dataset(), request.time_step()), "dataset"));
  RETURN_IF_ERROR(Stage(call, "derive", 0.2, 0.5));
  const field::Snapshot& source = *fields->snapshot();
  // Copy the grid and the arrays to write; the cached snapshot stays untouched.
  field::Snapshot out;
  out.grid = source.grid;
  out.valid = source.valid;
  out.time = source.time;
  if (!request.omit_source_arrays()) out.arrays = source.arrays;
  for (derived::Attribute a : attributes) {
    ASSIGN_OR_RETURN(auto array, registry_.Attribute(fields, a));
    out.arrays.push_back(*array);
  }
  RETURN_IF_ERROR(Stage(call, "encode", 0.5, 0.8));
  const std::string bytes = io::VtiBytes(out);
  out = field::Snapshot();  // the copies are not needed while the chunks go out
  RETURN_IF_ERROR(Stage(call, "send", 0.8, 1));
  return WriteChunks(bytes, "model/vnd.vtk.vti+xml", writer, call);
}

}  // namespace clearflow::server
