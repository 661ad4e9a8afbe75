# End-to-end tests: the real clearflow-server and clearflow CLI over loopback (label e2e).
find_package(nlohmann_json CONFIG REQUIRED)
clearflow_add_test(clearflow_e2e_tests
  SOURCES server_process.cc cli_e2e_test.cc integral_e2e_test.cc session_e2e_test.cc
          interactive_e2e_test.cc family_e2e_test.cc live_interact_e2e_test.cc live_view_test.cc
          interact_lifetime_e2e_test.cc visibility_e2e_test.cc glyph_e2e_test.cc
          reform_e2e_test.cc split_e2e_test.cc seeding_e2e_test.cc
  LIBS gRPC::grpc++ nlohmann_json::nlohmann_json clearflow::io clearflow::render clearflow::client
       clearflow::visibility
       clearflow::live_view Boost::headers
  LABEL e2e)
target_include_directories(clearflow_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(clearflow_e2e_tests clearflow-server clearflow)

add_test(NAME python_client_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(python_client_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME python_batch_example_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_batch_test.py
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(python_batch_example_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

# Request ids, progress, cancellation, the job queue, logs and drain (a server of their own
# with --workers 1).
clearflow_add_test(clearflow_operations_e2e_tests
  SOURCES server_process.cc operations_e2e_test.cc
  LIBS gRPC::grpc++ nlohmann_json::nlohmann_json clearflow::client
  LABEL e2e)
target_include_directories(clearflow_operations_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(clearflow_operations_e2e_tests clearflow-server clearflow)

add_test(NAME python_progress_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_progress_test.py
                 ${PROJECT_BINARY_DIR})
set_tests_properties(python_progress_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME python_visibility_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_visibility_test.py
                 ${PROJECT_BINARY_DIR})
set_tests_properties(python_visibility_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME python_glyphs_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_glyphs_test.py
                 ${PROJECT_BINARY_DIR})
set_tests_properties(python_glyphs_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME python_family_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_family_test.py
                 ${PROJECT_BINARY_DIR})
set_tests_properties(python_family_e2e PROPERTIES LABELS e2e TIMEOUT 300 SKIP_RETURN_CODE 77)

# The live view page's script under Node with a fake DOM and fetch. Always registered: without
# node (Debian's nodejs, installed by deploy/setup.sh) it fails rather than vanishing from the run.
find_program(CLEARFLOW_NODE NAMES node nodejs)
if(NOT CLEARFLOW_NODE)
  message(WARNING "node not found: the live_view_page test will fail (apt-get install nodejs)")
  set(CLEARFLOW_NODE /usr/bin/node)
endif()
add_test(NAME live_view_page
         COMMAND ${CLEARFLOW_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/live_view_page_test.js
                 ${PROJECT_SOURCE_DIR}/client/cpp/live_view.cc)
set_tests_properties(live_view_page PROPERTIES LABELS e2e TIMEOUT 60)

# The live view page in a real headless Chromium (DevTools protocol on a pipe): the first frame
# shows at once with a still camera, a drag turns the view. Fails where /usr/bin/chromium is
# missing (deploy/setup.sh --test-packages installs it; deploy/test.sh does that).
add_test(NAME live_view_browser_e2e
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/live_view_browser_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(live_view_browser_e2e PROPERTIES LABELS e2e TIMEOUT 180)

# A hostile data root: files naming paths outside it, messages without the server's paths,
# NaN velocities (issue 12, section 5; a server of its own with --data-root).
clearflow_add_test(clearflow_data_root_e2e_tests
  SOURCES server_process.cc data_root_e2e_test.cc
  LIBS gRPC::grpc++ nlohmann_json::nlohmann_json clearflow::io
  LABEL e2e)
target_include_directories(clearflow_data_root_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(clearflow_data_root_e2e_tests clearflow-server clearflow)

# ListDatasets / ListObjects pages over a data root of 10,000 files (a server of its own).
clearflow_add_test(clearflow_pagination_e2e_tests
  SOURCES server_process.cc pagination_e2e_test.cc
  LIBS gRPC::grpc++ nlohmann_json::nlohmann_json clearflow::client
  LABEL e2e)
target_include_directories(clearflow_pagination_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(clearflow_pagination_e2e_tests clearflow-server clearflow)
