# clearflow::proto: C++ messages and gRPC stubs generated from proto/clearflow/v1/*.proto (one
# file per area, the service in clearflow_service.proto) and the two google/rpc files the error
# details need (Debian 12 packages no googleapis protos). The Python client generates its stubs
# from the same list (client/python).
set(clearflow_proto_names clearflow/v1/clearflow_service.proto clearflow/v1/common.proto
    clearflow/v1/datasets.proto clearflow/v1/families.proto clearflow/v1/integral.proto
    clearflow/v1/operations.proto clearflow/v1/render.proto clearflow/v1/sessions.proto
    clearflow/v1/visibility.proto clearflow/v1/glyphs.proto clearflow/v1/reform.proto
    clearflow/v1/split.proto clearflow/v1/seeding.proto
    google/rpc/status.proto google/rpc/error_details.proto
    CACHE INTERNAL "the .proto files under proto/, relative to it")
set(clearflow_protos)
foreach(name ${clearflow_proto_names})
  list(APPEND clearflow_protos ${CMAKE_CURRENT_SOURCE_DIR}/${name})
endforeach()
set(clearflow_proto_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${clearflow_proto_out})
set(generated)
foreach(proto ${clearflow_protos})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  list(APPEND generated ${clearflow_proto_out}/${stem}.pb.cc ${clearflow_proto_out}/${stem}.pb.h
       ${clearflow_proto_out}/${stem}.grpc.pb.cc ${clearflow_proto_out}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${clearflow_proto_out}/${stem}.pb.cc ${clearflow_proto_out}/${stem}.pb.h
           ${clearflow_proto_out}/${stem}.grpc.pb.cc ${clearflow_proto_out}/${stem}.grpc.pb.h
    COMMAND protobuf::protoc
    ARGS --cpp_out=${clearflow_proto_out} --grpc_out=${clearflow_proto_out}
         --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
         -I ${CMAKE_CURRENT_SOURCE_DIR} ${proto}
    DEPENDS ${clearflow_protos} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${rel}")
endforeach()
add_library(clearflow_proto STATIC ${generated})
add_library(clearflow::proto ALIAS clearflow_proto)
target_include_directories(clearflow_proto PUBLIC ${clearflow_proto_out})
target_link_libraries(clearflow_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
