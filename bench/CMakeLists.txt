# Benchmarks (not tests: they print timings and assert nothing). One executable per
# benchmark, each added with clearflow_add_bench; Google Benchmark is there for those that
# want it (LIBS benchmark::benchmark), small harnesses with their own timing loop are fine.
#   clearflow_add_bench(NAME SOURCES a.cc LIBS clearflow::derived ...)
find_package(benchmark QUIET)
function(clearflow_add_bench name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} clearflow::warnings)
endfunction()

# Derived attributes (gradient, vorticity, Q, lambda2) on the 128^3 ABC field, 1 and all
# threads; bench/run_derived_vs_vtk.sh runs it next to VTK's vtkGradientFilter anchor.
clearflow_add_bench(derived_bench SOURCES derived_bench.cc
                    LIBS clearflow::derived clearflow::analytic OpenMP::OpenMP_CXX)

# Integral curves and stream surface against the vtkStreamTracer / vtkStreamSurface anchors
# (bench/run_integrate_vs_vtk.sh); added here for the integrate work, which owns the source.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integrate_bench.cc)
  clearflow_add_bench(integrate_bench SOURCES integrate_bench.cc
                      LIBS clearflow::common OpenMP::OpenMP_CXX)
endif()

# Renderer at 1024x768: 100k arrow glyphs, a 1M-triangle mesh opaque and at opacity 0.5 (OIT),
# time to first frame; bench/run_render_vs_vtk.sh runs it next to VTK's render anchors.
clearflow_add_bench(clearflow_render_bench SOURCES render_bench.cc LIBS clearflow::render)

# Visibility figures (Embree ray queries) on the render benchmark's mesh at 1024x768, one view and
# 26; bench/run_visibility_vs_vtk.sh runs it next to VTK's vtkModifiedBSPTree on the same rays.
clearflow_add_bench(visibility_bench SOURCES visibility_bench.cc
                    LIBS clearflow::visibility OpenMP::OpenMP_CXX)

# Interact stream: azimuth step -> PNG frame latency (p50/p99) and sustained frames/s against a
# running server; bench/run_interactive_vs_pvserver.sh runs it next to the pvserver anchor.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
clearflow_add_bench(interactive_latency_bench SOURCES interactive_latency_bench.cc
                    LIBS clearflow::client clearflow::io CLI11::CLI11 nlohmann_json::nlohmann_json
                         absl::strings)

# Multi-aspect glyph layout (Paper B), preset box, on the 128^3 ABC field and ../shared's box,
# one thread, derived fields cached: the issue's "< 100 ms per update on one core".
clearflow_add_bench(glyph_bench SOURCES glyph_bench.cc
                    LIBS clearflow::glyphs clearflow::analytic clearflow::io OpenMP::OpenMP_CXX)
target_compile_definitions(glyph_bench PRIVATE CLEARFLOW_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# Planar reformation (Paper D): ARAP from an LSCM start on the CGAL anchor's meshes (wavy100,
# scroll, scroll_bulge; wavy300 as a path); bench/run_reform_vs_cgal.sh runs it next to CGAL.
clearflow_add_bench(reform_bench SOURCES reform_bench.cc
                    LIBS clearflow::reform clearflow::io OpenMP::OpenMP_CXX)
target_compile_definitions(reform_bench PRIVATE CLEARFLOW_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# A family of 20 time-surface-like members of ~10k triangles reformed, stacked and summarized
# (the issue's "under 2 s on both cores").
clearflow_add_bench(reform_family_bench SOURCES reform_family_bench.cc
                    LIBS clearflow::reform OpenMP::OpenMP_CXX)

# Hierarchical splitting (Paper C): complexity field + best cut, and a three-level split, on a
# ~100k-triangle scroll and any stream surface .vtp given (1 and all threads).
clearflow_add_bench(split_bench SOURCES split_bench.cc LIBS clearflow::splitting clearflow::io OpenMP::OpenMP_CXX)
target_include_directories(split_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Symmetric Hausdorff matrix (Paper E's streamline dissimilarity): 1024 x 500-point polylines, the
# exact early break on 1 and 2 threads against the brute force on 2, then 2000 x 500 (fast only).
clearflow_add_bench(hausdorff_bench SOURCES hausdorff_bench.cc LIBS clearflow::seeding OpenMP::OpenMP_CXX)

# Expressive seeding (Paper E) end to end on box/box.vtk (the issue's ~2,000 streamlines of ~500
# points, 5 surfaces), per stage and per method, and the resampled matrix's error against the exact.
clearflow_add_bench(seeding_bench SOURCES seeding_bench.cc LIBS clearflow::seeding clearflow::io OpenMP::OpenMP_CXX)
target_compile_definitions(seeding_bench PRIVATE CLEARFLOW_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
# Classical MDS (Paper E's streamline embedding): n = 2000 into k = 5 on 1 and 2 threads, for the
# anchor's swiss-roll geodesic matrix kind, random R^10 points and ABC-flow Hausdorff matrices
# (--spectrum: the share of B's positive spectrum each k keeps). Compare with RESULTS.md's eigsh.
clearflow_add_bench(mds_bench SOURCES mds_bench.cc
                    LIBS clearflow::seeding clearflow::analytic OpenMP::OpenMP_CXX)
