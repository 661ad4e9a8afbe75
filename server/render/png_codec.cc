// libpng classic write API into a std::vector (level and filter control), simplified API for reads.
// Large frames with the SUB filter are deflated in parallel bands (see ParallelIdat) and handed to
// libpng as one IDAT chunk.
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>

#include "absl/strings/str_format.h"
#include "server/render/image.h"
#include "server/render/run_parts.h"

namespace clearflow::render {
namespace {

void WriteToVector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void FlushNothing(png_structp) {}

// Frames at least this large are deflated in parallel bands (a 1024x768 frame: ~9 ms in one
// deflate on this VM, the largest part of an interactive frame after the render).
constexpr size_t kParallelMinPixels = 256 * 1024;

// The zlib stream of the IDAT chunk of an RGB(A) image with the SUB filter on every row, deflated
// in `parts` bands of rows at once: each band is an independent raw deflate stream, every band but
// the last ended by a sync flush (byte-aligned, not final), so the bands concatenate into one valid
// deflate stream; the zlib header and the Adler-32 of all the filtered bytes (combined over the
// bands) wrap it. The bands do not see each other's history, which costs ~1% in size.
bool ParallelIdat(const Image& image, int channels, int level, int parts, std::vector<std::uint8_t>& out) {
  const size_t w = static_cast<size_t>(image.width), h = static_cast<size_t>(image.height);
  const size_t row_bytes = 1 + w * static_cast<size_t>(channels);
  std::vector<std::vector<std::uint8_t>> bands(static_cast<size_t>(parts));
  std::vector<uLong> adlers(static_cast<size_t>(parts)), lengths(static_cast<size_t>(parts));
  std::vector<char> part_ok(static_cast<size_t>(parts), 1);
  RunParts(parts, [&](int part) {
    const size_t r0 = h * static_cast<size_t>(part) / static_cast<size_t>(parts);
    const size_t r1 = h * static_cast<size_t>(part + 1) / static_cast<size_t>(parts);
    std::vector<std::uint8_t> filtered((r1 - r0) * row_bytes);
    for (size_t y = r0; y < r1; ++y) {
      const std::uint8_t* in = image.rgba.data() + y * w * 4;
      std::uint8_t* row = filtered.data() + (y - r0) * row_bytes;
      row[0] = 1;  // PNG filter type 1: SUB (each byte minus the same channel of the pixel before)
      std::uint8_t prev[4] = {0, 0, 0, 0};
      for (size_t x = 0; x < w; ++x) {
        for (int c = 0; c < channels; ++c) {
          const std::uint8_t v = in[x * 4 + static_cast<size_t>(c)];
          row[1 + x * static_cast<size_t>(channels) + static_cast<size_t>(c)] = static_cast<std::uint8_t>(v - prev[c]);
          prev[c] = v;
        }
      }
    }
    z_stream z{};
    if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
      part_ok[static_cast<size_t>(part)] = 0;
      return;
    }
    std::vector<std::uint8_t>& band = bands[static_cast<size_t>(part)];
    band.resize(deflateBound(&z, static_cast<uLong>(filtered.size())) + 16);
    z.next_in = filtered.data();
    z.avail_in = static_cast<uInt>(filtered.size());
    z.next_out = band.data();
    z.avail_out = static_cast<uInt>(band.size());
    const int flush = part + 1 == parts ? Z_FINISH : Z_SYNC_FLUSH;
    const int rc = deflate(&z, flush);
    part_ok[static_cast<size_t>(part)] = (flush == Z_FINISH ? rc == Z_STREAM_END : rc == Z_OK) && z.avail_in == 0;
    band.resize(band.size() - z.avail_out);
    deflateEnd(&z);
    adlers[static_cast<size_t>(part)] = adler32(adler32(0, nullptr, 0), filtered.data(), static_cast<uInt>(filtered.size()));
    lengths[static_cast<size_t>(part)] = static_cast<uLong>(filtered.size());
  });
  if (std::find(part_ok.begin(), part_ok.end(), 0) != part_ok.end()) return false;
  uLong adler = adlers[0];
  for (size_t i = 1; i < adlers.size(); ++i) adler = adler32_combine(adler, adlers[i], static_cast<z_off_t>(lengths[i]));
  out.clear();
  out.push_back(0x78);  // CMF: deflate, 32 KiB window
  out.push_back(0x01);  // FLG: no dictionary, "fastest" level, (0x78 * 256 + 0x01) % 31 == 0
  for (const auto& band : bands) out.insert(out.end(), band.begin(), band.end());
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(adler >> shift));
  return true;
}

}  // namespace

absl::StatusOr<std::vector<std::uint8_t>> EncodePng(const Image& image, const PngOptions& options) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 4) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "EncodePng: image is %dx%d with %d bytes, expected width, height >= 1 and width*height*4 bytes",
        image.width, image.height, image.rgba.size()));
  }
  if (options.compression_level < 0 || options.compression_level > 9) {
    return absl::InvalidArgumentError(
        absl::StrFormat("PngOptions.compression_level must be in [0, 9], got %d", options.compression_level));
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return absl::ResourceExhaustedError("png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return absl::ResourceExhaustedError("png_create_info_struct failed");
  }
  std::vector<std::uint8_t> out;
  out.reserve(image.rgba.size() / 8);
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return absl::InternalError("libpng reported an error while encoding");
  }
  png_set_write_fn(png, &out, WriteToVector, FlushNothing);
  png_set_compression_level(png, options.compression_level);
  png_set_filter(png, 0, options.filter);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               options.keep_alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int parts = PartsFor(static_cast<size_t>(image.width) * static_cast<size_t>(image.height), kParallelMinPixels, 4);
  std::vector<std::uint8_t> idat;
  if (options.filter == PNG_FILTER_SUB && parts > 1 &&
      ParallelIdat(image, options.keep_alpha ? 4 : 3, options.compression_level, parts, idat)) {
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), idat.data(), idat.size());
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
    png_destroy_write_struct(&png, &info);
    return out;
  }
  if (!options.keep_alpha) png_set_filler(png, 0, PNG_FILLER_AFTER);  // drop the 4th byte
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<size_t>(y)] =
        const_cast<png_bytep>(image.rgba.data() + static_cast<size_t>(y) * image.width * 4);
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

absl::StatusOr<Image> DecodePng(const std::vector<std::uint8_t>& png, std::int64_t max_pixels) {
  png_image img;
  std::memset(&img, 0, sizeof(img));
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, png.data(), png.size())) {
    return absl::InvalidArgumentError(absl::StrFormat("DecodePng: %s", img.message));
  }
  if (static_cast<std::int64_t>(img.width) * img.height > max_pixels) {
    png_image_free(&img);
    return absl::InvalidArgumentError(
        absl::StrFormat("DecodePng: %ux%u exceeds the limit of %d pixels", img.width, img.height, max_pixels));
  }
  img.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    return absl::InvalidArgumentError(absl::StrFormat("DecodePng: %s", img.message));
  }
  return out;
}

}  // namespace clearflow::render
