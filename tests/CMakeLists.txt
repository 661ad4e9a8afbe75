# Unit tests mirror common/: tests/unit/<folder>/*_test.cc become clearflow_<folder>_tests
# (label unit). tests/golden (renderer images) and tests/e2e (real server) add their own.
foreach(folder status math field mesh io derived analytic integrate surface view visibility)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/*_test.cc)
  if(sources)
    clearflow_add_test(clearflow_${folder}_tests SOURCES ${sources}
                       LIBS clearflow::common OpenMP::OpenMP_CXX LABEL unit)
  endif()
endforeach()
foreach(sub golden e2e server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
