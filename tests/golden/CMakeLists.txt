# Golden-image tests of the renderer (label golden): render 256x256 scenes and compare them with
# tests/golden/images/*.png under a tolerance. CLEARFLOW_UPDATE_GOLDEN=1 rewrites the goldens.
clearflow_add_test(clearflow_golden_tests
  SOURCES golden_test.cc errors_test.cc image_compare.cc test_scenes.cc shading_rate_test.cc
          subpixel_cull_test.cc impostor_test.cc flushed_chunks_test.cc ribbon_test.cc
          vertex_alpha_test.cc
  LIBS clearflow::render clearflow::status clearflow::math LABEL golden)
if(CLEARFLOW_SANITIZE MATCHES "address")
  target_sources(clearflow_golden_tests PRIVATE sanitizer_options.cc)
endif()
