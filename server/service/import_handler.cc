// ImportObject: a client-made .vtp (e.g. a mesh computed elsewhere) becomes a session object
// that Render and Interact can draw like a computed one.
#include "absl/strings/str_cat.h"
#include "common/io/vtp_reader.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/proto_convert.h"

namespace clearflow::server {
namespace {

// Below the server's 64 MiB message limit, so an oversized upload gets this message rather
// than a transport error whenever it reaches the handler at all.
constexpr size_t kMaxImportBytes = size_t{60} << 20;

}  // namespace

grpc::Status ClearFlowServiceImpl::ImportObject(grpc::ServerContext* context,
                                                const v1::ImportObjectRequest* request,
                                                v1::ObjectInfo* response) {
  return Serve(context, {"ImportObject", request->session(), request->dataset()}, response,
               [&](Call&) -> absl::Status {
    RETURN_IF_ERROR(sessions_.Get(request->session()).status());
    if (request->vtp().empty()) return status::InvalidField("vtp", "is empty");
    if (request->vtp().size() > kMaxImportBytes)
      return status::QuotaExceeded("vtp", absl::StrCat("vtp has ", request->vtp().size(),
                                                       " bytes; the limit is ", kMaxImportBytes));
    ASSIGN_OR_RETURN(mesh::PolyData poly, io::ParseVtp(request->vtp(), "ImportObjectRequest.vtp"));
    const std::string dataset = request->dataset().empty() ? "imported" : request->dataset();
    ASSIGN_OR_RETURN(std::string name,
                     sessions_.AddObject(request->session(), "imported", dataset, std::move(poly)));
    ASSIGN_OR_RETURN(auto object, sessions_.GetObject(name));
    ToProto(*object, *response);
    return absl::OkStatus();
  });
}

}  // namespace clearflow::server
