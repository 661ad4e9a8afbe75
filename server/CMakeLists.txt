# server/: the gRPC service (service/), dataset registry (dataset/) and clearflow-server.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED CONFIG)
find_package(Threads REQUIRED)

# The checks a request message gets before any dataset, session or GPU is touched (the request
# conversions of proto_convert and request_checks): pure functions, linked by the handlers and
# the fuzz targets in tests/fuzz.
add_library(clearflow_request_checks STATIC service/proto_convert.cc service/enum_convert.cc
            service/request_checks.cc)
add_library(clearflow::request_checks ALIAS clearflow_request_checks)
target_include_directories(clearflow_request_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_request_checks PUBLIC clearflow::proto clearflow::field
                      clearflow::integrate clearflow::surface clearflow::render
                      PRIVATE clearflow::status clearflow::warnings)

add_library(clearflow_server_core STATIC
  dataset/dataset_name.cc
  dataset/dataset_registry.cc
  log/log.cc
  service/clearflow_service.cc
  service/family_handlers.cc
  service/field_export.cc
  service/import_handler.cc
  service/integral_handlers.cc
  service/interact_handler.cc
  service/operation_handlers.cc
  service/operation_registry.cc
  service/page_token.cc
  service/render_handler.cc
  service/scene_builder.cc
  service/glyph_scene.cc
  service/box_plot_scene.cc
  service/serve.cc
  service/session_handlers.cc
  service/status_convert.cc
  service/visibility_handler.cc
  service/glyph_handler.cc
  service/reform_handler.cc
  service/split_handler.cc
  service/seeding_handler.cc
  session/session_store.cc
  service/worker_pool.cc)
add_library(clearflow::server_core ALIAS clearflow_server_core)
target_include_directories(clearflow_server_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_server_core PUBLIC clearflow::field clearflow::io clearflow::derived
                      clearflow::analytic clearflow::integrate clearflow::surface clearflow::visibility clearflow::glyphs clearflow::reform clearflow::splitting clearflow::seeding clearflow::render clearflow::proto
                      clearflow::request_checks
                      nlohmann_json::nlohmann_json Boost::headers Threads::Threads
                      PRIVATE clearflow::warnings)

add_executable(clearflow-server main.cc)
target_link_libraries(clearflow-server PRIVATE clearflow::server_core gRPC::grpc++_reflection
                      CLI11::CLI11 clearflow::warnings)
