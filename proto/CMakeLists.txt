# clearflow::proto: C++ messages and gRPC stubs generated from proto/clearflow/v1/*.proto.
# The Python client generates its stubs from the same files (client/python).
set(clearflow_protos ${CMAKE_CURRENT_SOURCE_DIR}/clearflow/v1/clearflow_service.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/clearflow/v1/visibility.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/clearflow/v1/glyphs.proto)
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
    DEPENDS ${proto} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${rel}")
endforeach()
add_library(clearflow_proto STATIC ${generated})
add_library(clearflow::proto ALIAS clearflow_proto)
target_include_directories(clearflow_proto PUBLIC ${clearflow_proto_out})
target_link_libraries(clearflow_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
