# Fuzzing of the readers, the CLI's parsers and the request checks (see README.md "Fuzzing").
# fuzz_inputs.cc holds one entry function per target; both builds use it:
#  - CLEARFLOW_FUZZ=ON (clang): fuzz_<target> libFuzzer binaries, one ctest each (label fuzz)
#    that replays tests/fuzz/regressions/<target>/ and then fuzzes a copy of corpus/<target>/.
#  - the normal build: clearflow_fuzz_replay_tests (label unit) runs the regression inputs and
#    the seed corpus through the same functions, without libFuzzer.
find_package(ZLIB REQUIRED)
add_library(clearflow_fuzz_inputs STATIC fuzz_inputs.cc scratch_root.cc)
target_include_directories(clearflow_fuzz_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearflow_fuzz_inputs PUBLIC absl::status absl::strings
                      PRIVATE clearflow::io clearflow::cli_parsers clearflow::request_checks
                              ZLIB::ZLIB clearflow::warnings)

# target name -> entry function and dictionary (tests/fuzz/dict/, "" = none)
set(clearflow_fuzz_targets
    "vtk_legacy:FuzzVtkLegacy:vtk_legacy" "vti:FuzzVti:vtk_xml" "pvd:FuzzPvd:vtk_xml"
    "nrrd_attached:FuzzNrrdAttached:nrrd" "nrrd_detached:FuzzNrrdDetached:nrrd"
    "vtp_import:FuzzVtpImport:vtk_xml" "seeds_csv:FuzzSeedsCsv:"
    "steps_file:FuzzStepsFile:steps_file" "streamlines_request:FuzzStreamlinesRequest:"
    "render_request:FuzzRenderRequest:")

if(CLEARFLOW_FUZZ)
  foreach(spec ${clearflow_fuzz_targets})
    string(REPLACE ":" ";" parts "${spec}")
    list(GET parts 0 name)
    list(GET parts 1 entry)
    list(LENGTH parts n)
    set(dict "")
    if(n GREATER 2)
      list(GET parts 2 dict_name)
      if(dict_name)
        set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${dict_name}.dict)
      endif()
    endif()
    add_executable(fuzz_${name} fuzz_target.cc)
    target_compile_definitions(fuzz_${name} PRIVATE CLEARFLOW_FUZZ_ENTRY=${entry})
    target_link_libraries(fuzz_${name} PRIVATE clearflow_fuzz_inputs clearflow::warnings)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                     ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${dict})
    # 20 s of fuzzing by default; the timeout leaves room for CLEARFLOW_FUZZ_SECONDS up to ~1 h.
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 4000)
  endforeach()
else()
  clearflow_add_test(clearflow_fuzz_replay_tests SOURCES fuzz_replay_test.cc
                     LIBS clearflow_fuzz_inputs LABEL unit)
endif()
