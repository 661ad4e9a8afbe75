// Helpers every RPC handler shares: Guarded() runs a handler and turns a stray exception (e.g.
// bad_alloc) into a status instead of taking the whole server down; WriteChunks() streams a
// file, stopping when the client goes away or cancels.
#pragma once

#include <algorithm>
#include <exception>
#include <new>
#include <utility>

#include <grpcpp/support/sync_stream.h>

#include "absl/strings/str_cat.h"
#include "clearflow/v1/clearflow_service.pb.h"
#include "server/service/call.h"
#include "server/service/status_convert.h"

namespace clearflow::server {

// Runs a handler and turns a stray exception into a status instead of taking the whole
// server down: bad_alloc becomes RESOURCE_EXHAUSTED, anything else INTERNAL.
template <typename Fn>
absl::Status GuardedStatus(const char* rpc, Fn&& fn) {
  try {
    return fn();
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError(absl::StrCat(rpc, ": out of memory"));
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(rpc, ": ", e.what()));
  } catch (...) {
    return absl::InternalError(absl::StrCat(rpc, ": unknown exception"));
  }
}
template <typename Fn>
grpc::Status Guarded(const char* rpc, Fn&& fn) {
  return ToGrpcStatus(GuardedStatus(rpc, std::forward<Fn>(fn)));
}

// Streams a file in chunks well under gRPC's default 4 MiB message limit, so any client can
// receive them; an empty file is sent as one empty chunk. Cancelled when the client went away.
// With a `call`, the chunks count as its bytes_out and its progress, and a cancelled call
// stops between chunks.
inline absl::Status WriteChunks(const std::string& bytes, const char* media_type,
                                grpc::ServerWriter<v1::FileChunk>& writer, Call* call = nullptr) {
  constexpr size_t kChunkBytes = size_t{1} << 20;
  size_t offset = 0;
  do {
    if (call && call->Cancelled())
      return absl::CancelledError(absl::StrCat("cancelled after ", offset, " of ", bytes.size(),
                                               " bytes were sent"));
    v1::FileChunk chunk;
    chunk.set_data(bytes.substr(offset, kChunkBytes));
    chunk.set_total_bytes(bytes.size());
    chunk.set_media_type(media_type);
    if (!writer.Write(chunk))
      return absl::CancelledError(absl::StrCat("client went away after ", offset, " of ",
                                               bytes.size(), " bytes"));
    offset += kChunkBytes;
    if (call) {
      call->AddBytesOut(chunk.data().size());
      call->Report(bytes.empty() ? 1.0 : double(std::min(offset, bytes.size())) / bytes.size());
    }
  } while (offset < bytes.size());
  return absl::OkStatus();
}

}  // namespace clearflow::server
