// Sessions and their objects: create, get, delete, list, fetch geometry.
#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/io/vtp_writer.h"
#include "common/status/field_violation.h"
#include "common/status/status_macros.h"
#include "server/service/clearflow_service.h"
#include "server/service/guarded.h"
#include "server/service/page_token.h"
#include "server/service/proto_convert.h"

namespace clearflow::server {
namespace {

void ToProto(const SessionInfo& info, v1::Session& out) {
  out.set_name(info.name);
  out.set_ttl_seconds(uint32_t(info.idle_ttl.count()));
  out.set_objects(info.objects);
  out.set_bytes(info.bytes);
}

}  // namespace

absl::StatusOr<std::string> ClearFlowServiceImpl::MaybeStore(const std::string& session,
                                                             const char* kind,
                                                             const std::string& dataset,
                                                             mesh::PolyData geometry) {
  if (session.empty()) return std::string();
  return sessions_.AddObject(session, kind, dataset, std::move(geometry));
}

grpc::Status ClearFlowServiceImpl::CreateSession(grpc::ServerContext* context,
                                                 const v1::CreateSessionRequest* request,
                                                 v1::Session* response) {
  return Serve(context, {"CreateSession", "", ""}, response, [&](Call&) -> absl::Status {
    ASSIGN_OR_RETURN(SessionInfo info,
                     sessions_.Create(std::chrono::seconds(request->ttl_seconds())));
    ToProto(info, *response);
    return absl::OkStatus();
  });
}

grpc::Status ClearFlowServiceImpl::GetSession(grpc::ServerContext* context,
                                              const v1::GetSessionRequest* request,
                                              v1::Session* response) {
  return Serve(context, {"GetSession", request->name(), ""}, response, [&](Call&) -> absl::Status {
    ASSIGN_OR_RETURN(SessionInfo info, sessions_.Get(request->name()));
    ToProto(info, *response);
    return absl::OkStatus();
  });
}

grpc::Status ClearFlowServiceImpl::DeleteSession(grpc::ServerContext* context,
                                                 const v1::DeleteSessionRequest* request,
                                                 v1::DeleteResponse* response) {
  return Serve(context, {"DeleteSession", request->name(), ""}, response,
               [&](Call&) { return sessions_.Delete(request->name()); });
}

grpc::Status ClearFlowServiceImpl::ListObjects(grpc::ServerContext* context,
                                               const v1::ListObjectsRequest* request,
                                               v1::ListObjectsResponse* response) {
  return Serve(
      context, {"ListObjects", request->session(), ""}, response, [&](Call&) -> absl::Status {
        ASSIGN_OR_RETURN(const int page_size, PageSize(request->page_size()));
        const std::string list = absl::StrCat("objects:", request->session());
        ASSIGN_OR_RETURN(const std::string after, DecodePageToken(request->page_token(), list));
        uint64_t last = 0;  // the sequence number of the previous page's last object
        if (!after.empty() && !absl::SimpleAtoi(after, &last))
          return status::InvalidField("page_token", "is not a next_page_token of this session");
        ASSIGN_OR_RETURN(auto objects, sessions_.ListObjects(request->session()));
        // Sequence numbers, not positions: objects deleted between pages shift nothing.
        auto it = std::upper_bound(objects.begin(), objects.end(), last,
                                   [](uint64_t n, const auto& o) { return n < o->sequence; });
        for (int n = 0; it != objects.end() && n < page_size; ++it, ++n)
          ToProto(**it, *response->add_objects());
        if (it != objects.end())  // the page is full (page_size >= 1), so it - 1 is on it
          response->set_next_page_token(EncodePageToken(list, absl::StrCat((*(it - 1))->sequence)));
        return absl::OkStatus();
      });
}

grpc::Status ClearFlowServiceImpl::GetObjectGeometry(grpc::ServerContext* context,
                                                     const v1::GetObjectGeometryRequest* request,
                                                     grpc::ServerWriter<v1::FileChunk>* writer) {
  return Serve(context, {"GetObjectGeometry", SessionOfName(request->name()), ""}, nullptr,
               [&](Call& call) -> absl::Status {
    ASSIGN_OR_RETURN(auto object, sessions_.GetObject(request->name()));
    RETURN_IF_ERROR(call.Stage("encode", 0, 0.5));
    const std::string bytes = io::VtpBytes(object->geometry);
    RETURN_IF_ERROR(call.Stage("send", 0.5, 1));
    return WriteChunks(bytes, "model/vnd.vtk.vtp+xml", *writer, &call);
  });
}

grpc::Status ClearFlowServiceImpl::DeleteObject(grpc::ServerContext* context,
                                                const v1::DeleteObjectRequest* request,
                                                v1::DeleteResponse* response) {
  return Serve(context, {"DeleteObject", SessionOfName(request->name()), ""}, response,
               [&](Call&) { return sessions_.DeleteObject(request->name()); });
}

}  // namespace clearflow::server
