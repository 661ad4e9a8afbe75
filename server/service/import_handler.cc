// ImportObject: a client-made .vtp (e.g. a mesh computed elsewhere) becomes a session object
// that Render and Interact can draw like a computed one.
#include "absl/strings/str_cat.h"
#include "common/io/vtp_reader.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"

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
    if (request->vtp().empty()) return absl::InvalidArgumentError("vtp is empty");
    if (request->vtp().size() > kMaxImportBytes)
      return absl::ResourceExhaustedError(absl::StrCat("vtp has ", request->vtp().size(),
                                                       " bytes; the limit is ", kMaxImportBytes));
    ASSIGN_OR_RETURN(mesh::PolyData poly, io::ParseVtp(request->vtp(), "ImportObjectRequest.vtp"));
    const std::string dataset = request->dataset().empty() ? "imported" : request->dataset();
    ASSIGN_OR_RETURN(std::string name,
                     sessions_.AddObject(request->session(), "imported", dataset, std::move(poly)));
    ASSIGN_OR_RETURN(auto object, sessions_.GetObject(name));
    response->set_name(object->name);
    response->set_kind(object->kind);
    response->set_dataset(object->dataset);
    response->set_points(uint64_t(object->geometry.NumPoints()));
    response->set_lines(uint64_t(object->geometry.NumLines()));
    response->set_triangles(object->geometry.triangles.size());
    for (const auto& a : object->geometry.point_data) response->add_point_arrays(a.name);
    response->set_bytes(object->bytes);
    return absl::OkStatus();
  });
}

}  // namespace clearflow::server
