# client/: the C++ client library, the clearflow CLI, and the Python client package.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

add_library(clearflow_client STATIC cpp/clearflow_client.cc cpp/family_client.cc)
add_library(clearflow::client ALIAS clearflow_client)
target_include_directories(clearflow_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_client PUBLIC clearflow::proto clearflow::status absl::status
                      absl::statusor PRIVATE clearflow::warnings)

# The CLI's browser live view of the interactive stream (Boost.Asio sockets).
add_library(clearflow_live_view STATIC cpp/live_view.cc)
add_library(clearflow::live_view ALIAS clearflow_live_view)
target_include_directories(clearflow_live_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_live_view PUBLIC absl::status absl::statusor
                      PRIVATE Boost::headers absl::strings Threads::Threads clearflow::warnings)

# The CLI's file parsers (seeds CSV, interactive steps file), a library so that tests/fuzz
# fuzzes the code the CLI runs.
add_library(clearflow_cli_parsers STATIC cpp/cli/seeds_csv.cc cpp/cli/steps_file.cc)
add_library(clearflow::cli_parsers ALIAS clearflow_cli_parsers)
target_include_directories(clearflow_cli_parsers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_cli_parsers PUBLIC clearflow::proto absl::status absl::statusor
                      absl::strings PRIVATE clearflow::warnings)

add_executable(clearflow cpp/main.cc cpp/cli/cli_context.cc cpp/cli/dataset_verbs.cc
               cpp/cli/integral_verbs.cc cpp/cli/session_verbs.cc
               cpp/cli/interactive_verbs.cc cpp/cli/family_verbs.cc
               cpp/cli/operation_verbs.cc cpp/cli/visibility_verbs.cc
               cpp/cli/api_names.cc cpp/cli/glyph_verbs.cc
               cpp/cli/reform_verbs.cc cpp/cli/split_verbs.cc cpp/cli/seeding_verbs.cc)
target_link_libraries(clearflow PRIVATE clearflow::client clearflow::cli_parsers clearflow::live_view CLI11::CLI11 nlohmann_json::nlohmann_json
                      absl::strings
                      clearflow::warnings)

# Python client: stubs generated from the same .proto at build time into build/python, next
# to a copy of the hand-written package, so `PYTHONPATH=build/python /usr/bin/python3` works.
find_program(CLEARFLOW_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(py_out ${PROJECT_BINARY_DIR}/python)
set(py_proto)
set(py_generated ${py_out}/clearflow/v1/clearflow_service_pb2_grpc.py)
foreach(name ${clearflow_proto_names})
  list(APPEND py_proto ${PROJECT_SOURCE_DIR}/proto/${name})
  string(REGEX REPLACE "\\.proto$" "_pb2.py" generated ${name})
  list(APPEND py_generated ${py_out}/${generated})
endforeach()
file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/clearflow/*.py)
# google/rpc/ gets no __init__.py: `google` stays a namespace package, so google.protobuf from
# Debian's python3-protobuf and our google.rpc import side by side.
add_custom_command(
  OUTPUT ${py_generated} ${py_out}/clearflow/v1/__init__.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}/clearflow/v1 ${py_out}/google/rpc
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR}/proto --python_out=${py_out}
          --grpc_python_out=${py_out}
          --plugin=protoc-gen-grpc_python=${CLEARFLOW_GRPC_PYTHON_PLUGIN} ${py_proto}
  COMMAND ${CMAKE_COMMAND} -E touch ${py_out}/clearflow/v1/__init__.py
  DEPENDS ${py_proto}
  COMMENT "protoc (python) proto/clearflow/v1/*.proto proto/google/rpc/*.proto")
add_custom_command(
  OUTPUT ${py_out}/clearflow/.copied
  COMMAND ${CMAKE_COMMAND} -E copy ${py_sources} ${py_out}/clearflow/
  COMMAND ${CMAKE_COMMAND} -E touch ${py_out}/clearflow/.copied
  DEPENDS ${py_sources}
  COMMENT "python client package -> build/python")
add_custom_target(clearflow_python ALL DEPENDS ${py_generated} ${py_out}/clearflow/.copied)
