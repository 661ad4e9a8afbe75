# Unit tests mirror common/: tests/unit/<folder>/*_test.cc become clearflow_<folder>_tests
# (label unit). tests/golden (renderer images) and tests/e2e (real server) add their own.
foreach(folder status math field mesh memory io derived analytic integrate surface view visibility glyphs reform splitting seeding)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/*_test.cc)
  if(sources)
    clearflow_add_test(clearflow_${folder}_tests SOURCES ${sources}
                       LIBS clearflow::common OpenMP::OpenMP_CXX LABEL unit)
  endif()
endforeach()
# Under ASan, the memory tests see a vector's reserved-but-unused storage as poisoned (libstdc++'s
# annotations; only this self-contained binary, since partly annotated code reports falsely).
if(CLEARFLOW_SANITIZE MATCHES "address")
  target_compile_definitions(clearflow_memory_tests PRIVATE _GLIBCXX_SANITIZE_VECTOR=1)
endif()
foreach(sub golden e2e server client fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
