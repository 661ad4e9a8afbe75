# clearflow::<folder>: pure algorithms and data (no gRPC, no GL), one static library per folder.
# Sources are collected per folder so new files drop in without touching this list; a folder
# without .cc files yet is an INTERFACE library.
function(clearflow_common_library folder)
  cmake_parse_arguments(arg "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  set(target clearflow_${folder})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${arg_PUBLIC_DEPS}
                          PRIVATE clearflow::warnings ${arg_PRIVATE_DEPS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${arg_PUBLIC_DEPS})
  endif()
  add_library(clearflow::${folder} ALIAS ${target})
endfunction()

set(clearflow_absl absl::status absl::statusor absl::strings absl::str_format)
clearflow_common_library(status PUBLIC_DEPS ${clearflow_absl})
clearflow_common_library(math PUBLIC_DEPS Eigen3::Eigen)
clearflow_common_library(field PUBLIC_DEPS clearflow::math clearflow::status
                         PRIVATE_DEPS OpenMP::OpenMP_CXX Threads::Threads)
clearflow_common_library(mesh PUBLIC_DEPS clearflow::field)
clearflow_common_library(io PUBLIC_DEPS clearflow::field clearflow::mesh
                         PRIVATE_DEPS ZLIB::ZLIB OpenMP::OpenMP_CXX)
clearflow_common_library(derived PUBLIC_DEPS clearflow::field PRIVATE_DEPS OpenMP::OpenMP_CXX)
clearflow_common_library(analytic PUBLIC_DEPS clearflow::field PRIVATE_DEPS OpenMP::OpenMP_CXX)
clearflow_common_library(integrate PUBLIC_DEPS clearflow::field clearflow::mesh clearflow::derived
                         PRIVATE_DEPS OpenMP::OpenMP_CXX)
clearflow_common_library(surface PUBLIC_DEPS clearflow::integrate clearflow::mesh
                         PRIVATE_DEPS OpenMP::OpenMP_CXX)
# The orbit camera, its pixel rays and view sets (the renderer draws with the same camera).
clearflow_common_library(view PUBLIC_DEPS clearflow::math clearflow::mesh)
# Ray queries (Intel Embree 3) and the occlusion figures computed with them.
clearflow_common_library(visibility PUBLIC_DEPS clearflow::view clearflow::mesh clearflow::status
                         PRIVATE_DEPS embree OpenMP::OpenMP_CXX)
# Multi-aspect glyphs (Paper B): relevance transfer functions, coherency, pruning, presets.
clearflow_common_library(glyphs PUBLIC_DEPS clearflow::derived clearflow::field)
# Planar reformation of surfaces and families (Paper D): ARAP with a conformal start, distortion,
# metric tensor, transformed attributes, stacking and per-point statistics. Eigen's SimplicialLDLT
# for the constant ARAP matrix (factorised once per surface).
clearflow_common_library(reform PUBLIC_DEPS clearflow::mesh clearflow::math clearflow::status
                         PRIVATE_DEPS OpenMP::OpenMP_CXX)
# Hierarchical splitting of self-occluded surfaces (Paper C): occlusion complexity by ray
# queries (the visibility library's Embree scene), exact iso-line cuts, the splitting tree and
# its exploded view.
clearflow_common_library(splitting PUBLIC_DEPS clearflow::mesh clearflow::status clearflow::view
                         PRIVATE_DEPS clearflow::visibility OpenMP::OpenMP_CXX)
# Expressive seeding (Paper E): the seeding plane, the exact symmetric Hausdorff matrix between
# streamlines, classical MDS, the similarity tensor field, tensor lines, the Edmunds et al.
# baselines and the figures that compare them (the visibility and splitting libraries' ray scenes).
clearflow_common_library(seeding PUBLIC_DEPS clearflow::mesh clearflow::math clearflow::status
                         clearflow::integrate clearflow::surface clearflow::view
                         PRIVATE_DEPS clearflow::visibility clearflow::splitting OpenMP::OpenMP_CXX)
# No FMA contraction: the fast and brute-force Hausdorff paths must round each distance alike.
target_compile_options(clearflow_seeding PRIVATE -ffp-contract=off)
# Spectra (header-only, Debian libspectra-dev): the partial symmetric eigensolver of classical MDS,
# which needs only the k largest eigenpairs of the n x n double-centred matrix.
find_path(CLEARFLOW_SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h)
if(NOT CLEARFLOW_SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR "Spectra/SymEigsSolver.h not found: install the Debian package libspectra-dev "
                      "(deploy/setup.sh lists it) or set CLEARFLOW_SPECTRA_INCLUDE_DIR")
endif()
target_include_directories(clearflow_seeding SYSTEM PRIVATE ${CLEARFLOW_SPECTRA_INCLUDE_DIR})

# Everything in common/, for the server and tools.
add_library(clearflow_common INTERFACE)
target_link_libraries(clearflow_common INTERFACE clearflow::field clearflow::mesh clearflow::io
                      clearflow::derived clearflow::analytic clearflow::integrate
                      clearflow::surface clearflow::view clearflow::visibility clearflow::glyphs
                      clearflow::reform clearflow::splitting clearflow::seeding)
add_library(clearflow::common ALIAS clearflow_common)
