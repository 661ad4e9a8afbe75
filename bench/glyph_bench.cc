// Times the multi-aspect glyph layout (Paper B): preset `box`, all three attributes, on the
// 128^3 ABC field and on ../shared/data/box/box.vtk (64^3 OpenFOAM), with the derived fields
// cached (as the server holds them). One thread (the target: < 100 ms per update on
// one core). Prints, per dataset, the median of --repeats runs (after a warm-up) of
//   layout     relevance + region tree + cut for all three attributes (a new transfer function)
//   per attribute: its share, samples, relevant samples and glyphs
// and "RESULT key=value" lines for scripts.
//
// Usage: glyph_bench [--threshold 0.9] [--repeats 7] [--stride 0 (auto: longest axis / 32)]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "common/analytic/analytic_flow.h"
#include "common/analytic/sampling.h"
#include "common/glyphs/glyph_layout.h"
#include "common/glyphs/presets.h"
#include "common/io/dataset_reader.h"

#ifndef CLEARFLOW_SHARED_DIR
#define CLEARFLOW_SHARED_DIR "../shared"
#endif

namespace {

using namespace clearflow;

void Run(const char* name, std::shared_ptr<const field::Snapshot> snapshot, double threshold,
         int repeats, int stride) {
  derived::DerivedFields fields(snapshot);
  const math::Index3 dims = snapshot->grid.Dims();
  if (stride <= 0) stride = glyphs::DefaultStride(dims);
  auto preset = glyphs::PresetLayout("box", math::Vec3::UnitX(), fields, stride);
  if (!preset.ok()) {
    std::fprintf(stderr, "%s: %s\n", name, std::string(preset.status().message()).c_str());
    std::exit(1);
  }
  glyphs::GlyphLayoutParams params;
  params.attributes = *preset;
  params.threshold = threshold;
  params.stride = stride;
  std::vector<double> wall;
  glyphs::GlyphLayout layout;
  for (int r = 0; r <= repeats; ++r) {  // r = 0 is the warm-up (computes the derived fields)
    const auto t0 = std::chrono::steady_clock::now();
    auto computed = glyphs::ComputeGlyphLayout(fields, params);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!computed.ok()) {
      std::fprintf(stderr, "%s: %s\n", name, std::string(computed.status().message()).c_str());
      std::exit(1);
    }
    if (r > 0) wall.push_back(ms);
    layout = *std::move(computed);
  }
  std::sort(wall.begin(), wall.end());
  const double median = wall[wall.size() / 2];
  std::printf("%s (%lldx%lldx%lld, stride %d, tau %.2f): layout %.1f ms (min %.1f, max %.1f)\n", name,
              (long long)dims.x(), (long long)dims.y(), (long long)dims.z(), stride, threshold, median,
              wall.front(), wall.back());
  int64_t total = 0;
  for (const glyphs::AttributeSummary& a : layout.attributes) {
    std::printf("  %-9s samples %7lld relevant %7lld glyphs %6lld (%.1fx fewer) %.1f ms\n",
                std::string(glyphs::GlyphAttributeName(a.attribute)).c_str(), (long long)a.samples,
                (long long)a.relevant, (long long)a.glyphs,
                a.glyphs ? double(a.relevant) / double(a.glyphs) : 0.0, a.seconds * 1e3);
    std::printf("RESULT %s_%s_glyphs=%lld\n", name, std::string(glyphs::GlyphAttributeName(a.attribute)).c_str(),
                (long long)a.glyphs);
    total += a.glyphs;
  }
  std::printf("RESULT %s_layout_ms=%.2f\nRESULT %s_glyphs=%lld\n", name, median, name, (long long)total);
}

}  // namespace

int main(int argc, char** argv) {
  double threshold = 0.9;
  int repeats = 7, stride = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threshold")) threshold = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--stride")) stride = std::atoi(argv[i + 1]);
  }
  omp_set_num_threads(1);
  Run("abc", std::make_shared<field::Snapshot>(
                 analytic::SampleAnalyticFlow(*analytic::FindAnalyticFlow("abc"), {128, 128, 128}, 0.0)),
      threshold, repeats, stride);
  const std::string box = std::string(CLEARFLOW_SHARED_DIR) + "/data/box/box.vtk";
  auto snapshot = io::ReadSnapshot(box);
  if (!snapshot.ok()) {
    std::printf("box: skipped (%s)\n", std::string(snapshot.status().message()).c_str());
    return 0;
  }
  Run("box", std::make_shared<field::Snapshot>(*std::move(snapshot)), threshold, repeats, stride);
  return 0;
}
