#include "server/render/depth_complexity_image.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "server/render/color_map.h"
#include "server/render/legend.h"

namespace clearflow::render {

Image DepthComplexityImage(const std::vector<uint16_t>& counts, int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.assign(size_t(width) * size_t(height) * 4, 255);
  int max = 1;
  for (uint16_t c : counts) max = std::max(max, int(c));
  // Bytes as the legend's bar writes the same map (DrawLegends), so the two match.
  auto encode = [](float c) { return uint8_t(std::lround(255.0f * std::clamp(c, 0.0f, 1.0f))); };
  std::vector<std::array<uint8_t, 3>> palette(size_t(max) + 1);
  palette[0] = {encode(0.90f), encode(0.92f), encode(0.94f)};  // between the renderer's background greys
  for (int k = 1; k <= max; ++k) {
    const Eigen::Vector3f c = MapScalar(ColorMapId::kYlOrRd, float(k), 1.0f, float(max));
    palette[size_t(k)] = {encode(c[0]), encode(c[1]), encode(c[2])};
  }
  for (size_t p = 0; p < counts.size() && p < size_t(width) * size_t(height); ++p)
    std::copy_n(palette[counts[p]].begin(), 3, &image.rgba[4 * p]);
  Legend legend;
  legend.title = "layers";
  legend.color_map = ColorMapId::kYlOrRd;
  legend.range_min = 1;
  legend.range_max = float(max);
  DrawLegends(image, {legend}, false);
  return image;
}

}  // namespace clearflow::render
