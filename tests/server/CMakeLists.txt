# Server pieces that need neither gRPC nor GL (label unit).
find_package(Threads REQUIRED)
clearflow_add_test(clearflow_server_tests SOURCES latest_wins_test.cc stream_owner_test.cc
                   LIBS Threads::Threads LABEL unit)
target_include_directories(clearflow_server_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The service's worker pool, operation registry, the registry's derived-data cache, the
# session store, the request conversions and the scene builder (label unit; they link the
# server core but start no server and need no GL context).
clearflow_add_test(clearflow_server_core_tests
                   SOURCES worker_pool_test.cc operation_registry_test.cc derived_cache_test.cc
                           session_store_test.cc proto_convert_test.cc scene_builder_test.cc
                           status_convert_test.cc request_checks_test.cc
                   LIBS clearflow::server_core LABEL unit)

# Dataset names and the registry over a hostile data root: confinement to the root, messages
# without the server's paths, NaN points (label unit).
clearflow_add_test(clearflow_data_root_tests
                   SOURCES dataset_name_test.cc data_root_registry_test.cc
                   LIBS clearflow::server_core LABEL unit)
