// Bad input for every reader: truncated files, lying sizes, bad base64 and zlib data, missing
// arrays and garbage. Each must give a non-OK status naming the file, never a crash or a huge
// allocation (the lying sizes would need terabytes if believed). NaN values are no error
// (nonfinite_test.cc).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "common/io/dataset_reader.h"
#include "common/io/nrrd_reader.h"
#include "common/io/pvd_reader.h"
#include "common/io/vti_reader.h"
#include "common/io/vti_writer.h"
#include "common/io/vtk_legacy_reader.h"
#include "common/io/vtp_reader.h"
#include "tests/unit/io/io_test_util.h"

namespace clearflow::io {
namespace {

using testing::FixturePath;
using testing::ReadAll;
using testing::ScratchDir;

// Writes `bytes` as `name` and expects ReadSnapshot (or `read`) to fail naming the file.
template <typename Read>
void ExpectRejectedBy(Read read, const ScratchDir& dir, const std::string& name,
                      const std::string& bytes, absl::string_view must_mention = "") {
  const std::string path = dir.Write(name, bytes);
  const auto result = read(path);
  ASSERT_FALSE(result.ok()) << name << " was accepted";
  const absl::string_view msg = result.status().message();
  if (std::getenv("CLEARFLOW_IO_PRINT_ERRORS")) std::cout << result.status() << "\n";
  EXPECT_NE(msg.find(name), absl::string_view::npos) << msg;
  if (!must_mention.empty()) {
    EXPECT_NE(msg.find(must_mention), absl::string_view::npos) << msg;
  }
}

void ExpectRejected(const ScratchDir& dir, const std::string& name, const std::string& bytes,
                    absl::string_view must_mention = "") {
  ExpectRejectedBy([](const std::string& p) { return ReadSnapshot(p); }, dir, name, bytes,
                   must_mention);
}

// The appended-data offset of array `name` in a VTK XML file, and the absolute position of
// that array's first byte.
size_t AppendedOffset(const std::string& xml, const std::string& name) {
  const size_t at = xml.find("offset=\"", xml.find("Name=\"" + name + "\"")) + 8;
  return std::stoul(xml.substr(at, xml.find('"', at) - at));
}
size_t AppendedPosition(const std::string& xml, const std::string& name) {
  return xml.find('_', xml.find("<AppendedData")) + 1 + AppendedOffset(xml, name);
}

// Cuts a valid file at offsets spread over its data (not in the trailing closing tags or
// newline, whose loss does not lose data).
class Truncated : public ::testing::TestWithParam<const char*> {};

TEST_P(Truncated, AtSeveralOffsets) {
  ScratchDir dir("trunc");
  const std::string name = GetParam();
  const std::string bytes = ReadAll(FixturePath(name));
  ASSERT_FALSE(bytes.empty());
  ASSERT_TRUE(ReadSnapshot(FixturePath(name)).ok());
  // The data ends before the closing tags of XML files; stop a little short of the end.
  size_t end = bytes.size();
  if (const size_t tags = bytes.rfind("</AppendedData>"); tags != std::string::npos)
    end = tags - 4;
  else if (const size_t piece = bytes.rfind("</PointData>"); piece != std::string::npos)
    end = piece;
  end -= 8;
  const std::string ext = std::filesystem::path(name).extension().string();
  for (size_t cut : {size_t{0}, size_t{1}, size_t{7}, end / 8, end / 4, end / 3, end / 2,
                     2 * end / 3, 7 * end / 8, end}) {
    SCOPED_TRACE(cut);
    ExpectRejected(dir, absl::StrCat("cut_", cut, ext), bytes.substr(0, cut));
  }
}

INSTANTIATE_TEST_SUITE_P(EveryFormat, Truncated,
                         ::testing::Values("legacy_binary.vtk", "legacy_ascii.vtk",
                                           "image_ascii.vti", "image_binary_zlib_u32.vti",
                                           "image_binary_raw_u64.vti", "image_appended_raw_u32.vti",
                                           "image_appended_zlib_u64.vti",
                                           "image_appended_b64_zlib_u64.vti", "vector_raw.nrrd",
                                           "scalar_gzip.nrrd"));

TEST(LyingSizes, LegacyDimensions) {
  ScratchDir dir("lie");
  const std::string head = "# vtk DataFile Version 3.0\nlies\nBINARY\nDATASET STRUCTURED_POINTS\n";
  ExpectRejected(dir, "huge.vtk",
                 head +
                     "DIMENSIONS 1000000 1000000 1000000\nORIGIN 0 0 0\n"
                     "SPACING 1 1 1\nPOINT_DATA 1000000000000000000\n"
                     "SCALARS p float 1\nLOOKUP_TABLE default\n0000");
  // Within the point limit but far more than the file holds: caught before allocating.
  ExpectRejected(dir, "short.vtk",
                 head +
                     "DIMENSIONS 1000 1000 1000\nORIGIN 0 0 0\n"
                     "SPACING 1 1 1\nPOINT_DATA 1000000000\n"
                     "SCALARS p float 1\nLOOKUP_TABLE default\n0000",
                 "only");
  ExpectRejected(dir, "mismatch.vtk", head + "DIMENSIONS 2 2 2\nPOINT_DATA 9\n", "POINT_DATA");
  ExpectRejected(dir, "negative.vtk", head + "DIMENSIONS -3 2 2\nPOINT_DATA 9\n", "DIMENSIONS");
  ExpectRejected(dir, "ascii_short.vtk",
                 "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                 "DIMENSIONS 1000 1000 1000\nPOINT_DATA 1000000000\nSCALARS p float\n1 2 3\n");
}

TEST(LyingSizes, VtiExtentAndHeaders) {
  ScratchDir dir("lie");
  const std::string good = ReadAll(FixturePath("image_appended_raw_u32.vti"));
  ExpectRejected(dir, "huge.vti",
                 absl::StrReplaceAll(good, {{"2 6 1 4 3 5", "0 999999 0 999999 0 999999"}}));
  ExpectRejected(dir, "big.vti", absl::StrReplaceAll(good, {{"2 6 1 4 3 5", "0 999 0 999 0 99"}}));
  // A header claiming 2^31 bytes for an array of 240: the declared size must match.
  std::string bad = good;
  const size_t data = AppendedPosition(bad, "p");  // p's header
  bad[data] = '\0', bad[data + 1] = '\0', bad[data + 2] = '\0', bad[data + 3] = char(0x80);
  ExpectRejected(dir, "header.vti", bad, "header declares");
  // A compression header with 2^32-1 blocks.
  std::string z = ReadAll(FixturePath("image_appended_zlib_u32.vti"));
  const size_t zdata = z.find('_', z.find("<AppendedData")) + 1;
  for (int i = 0; i < 4; ++i) z[zdata + size_t(i)] = char(0xff);
  ExpectRejected(dir, "blocks.vti", z, "blocks");
  const std::string p_offset = absl::StrCat("offset=\"", AppendedOffset(good, "p"), "\"");
  ExpectRejected(dir, "offset.vti", absl::StrReplaceAll(good, {{p_offset, "offset=\"99999999\""}}),
                 "offset");
}

TEST(LyingSizes, NrrdSizes) {
  ScratchDir dir("lie");
  ExpectRejected(dir, "huge.nrrd",
                 "NRRD0004\ntype: float\ndimension: 3\nsizes: 1000000 1000000 1000000\n"
                 "endian: little\nencoding: raw\n\n0000");
  ExpectRejected(dir, "short.nrrd",
                 "NRRD0004\ntype: float\ndimension: 3\nsizes: 1000 1000 100\n"
                 "endian: little\nencoding: raw\n\n0000",
                 "only");
  ExpectRejected(dir, "bomb.nrrd",
                 "NRRD0004\ntype: float\ndimension: 3\nsizes: 1000 1000 100\n"
                 "endian: little\nencoding: gzip\n\n0000",
                 "cannot hold");
  ExpectRejected(dir, "dims.nrrd", "NRRD0004\ntype: float\ndimension: 5\nsizes: 1 1 1 1 1\n\n",
                 "dimension");
  ExpectRejected(dir, "comps.nrrd",
                 "NRRD0004\ntype: float\ndimension: 4\nsizes: 2 2 2 2\nendian: little\n"
                 "encoding: raw\n\n",
                 "size 1, 3 or 9");
  ExpectRejected(dir, "rotated.nrrd",
                 "NRRD0004\ntype: float\ndimension: 3\nsizes: 1 1 1\nspace directions: "
                 "(0,1,0) (1,0,0) (0,0,1)\nendian: little\nencoding: raw\n\n0000",
                 "axis-aligned");
  ExpectRejected(dir, "nodata.nhdr",
                 "NRRD0004\ntype: float\ndimension: 3\nsizes: 1 1 1\nendian: little\n"
                 "encoding: raw\ndata file: missing.raw\n",
                 "missing.raw");
}

TEST(BadEncoding, Base64) {
  ScratchDir dir("b64");
  std::string bin = ReadAll(FixturePath("image_binary_raw_u32.vti"));
  const size_t at = bin.find("format=\"binary\"", bin.find("Name=\"p\""));
  const size_t text = bin.find('>', at) + 20;
  bin[text] = '!';
  ExpectRejected(dir, "bad_inline.vti", bin, "base64");
  std::string app = ReadAll(FixturePath("image_appended_b64_raw_u32.vti"));
  app[app.find('_', app.find("<AppendedData")) + 80] = '*';
  ExpectRejected(dir, "bad_appended.vti", app, "base64");
}

TEST(BadEncoding, Zlib) {
  ScratchDir dir("zlib");
  std::string z = ReadAll(FixturePath("image_appended_zlib_u32.vti"));
  // Garble p's compressed block (after its 16-byte header) but not its sizes.
  const size_t p_block = AppendedPosition(z, "p") + 16;  // 1 block: 4 UInt32 header words
  for (size_t i = 0; i < 12; ++i) z[p_block + 2 + i] ^= char(0x5a);
  ExpectRejected(dir, "bad_block.vti", z, "zlib");
  // Many small blocks (inflated in parallel): a damaged one in the middle is named.
  field::Snapshot snap;
  snap.grid =
      field::UniformGrid::Make(math::Index3(64, 16, 1), math::Vec3::Zero(), math::Vec3::Ones());
  snap.arrays.push_back({"ramp", field::ArrayKind::kScalar, {}});
  for (int i = 0; i < 1024; ++i) snap.arrays[0].values.push_back(float(i));
  VtiWriteOptions small;
  small.zlib_block_bytes = 64;
  std::string many = VtiBytes(snap, small);
  const size_t ramp = AppendedPosition(many, "ramp");
  const size_t header = 8 * (3 + 64);
  // Block sizes are UInt64; flip bytes inside block 40's data.
  size_t start = ramp + header;
  for (int b = 0; b < 40; ++b) start += size_t(uint8_t(many[ramp + 24 + 8 * b]));
  for (size_t i = 2; i < 8; ++i) many[start + i] ^= char(0x77);
  ExpectRejected(dir, "many_blocks.vti", many, "zlib block 40");
  std::string g = ReadAll(FixturePath("scalar_gzip.nrrd"));
  const size_t body = g.find("\n\n") + 2;
  for (size_t i = 12; i < 30; ++i) g[body + i] ^= char(0x33);
  ExpectRejected(dir, "bad.nrrd", g, "gzip");
}

TEST(MissingArrays, EveryReader) {
  ScratchDir dir("missing");
  ExpectRejected(dir, "none.vtk",
                 "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                 "DIMENSIONS 2 2 1\nPOINT_DATA 4\n",
                 "no point-data array");
  ExpectRejected(dir, "only2.vtk",
                 "# vtk DataFile Version 2.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"
                 "DIMENSIONS 2 1 1\nPOINT_DATA 2\nFIELD f 1\nuv 2 2 float\n1 2 3 4\n",
                 "no point-data array");
  std::string vti = ReadAll(FixturePath("image_ascii.vti"));
  const size_t a = vti.find("<PointData"), b = vti.find("</PointData>") + 12;
  ExpectRejected(dir, "none.vti", vti.substr(0, a) + vti.substr(b), "no point-data array");
  ExpectRejected(
      dir, "nopiece.vti",
      "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 1\"></ImageData></VTKFile>",
      "Piece");
  ExpectRejected(dir, "rotated.vti",
                 absl::StrReplaceAll(
                     vti, {{"Direction=\"1 0 0 0 1 0 0 0 1\"", "Direction=\"0 1 0 1 0 0 0 0 1\""}}),
                 "Direction");
  ExpectRejected(dir, "polydata.vti",
                 absl::StrReplaceAll(vti, {{"type=\"ImageData\"", "type=\"PolyData\""}}),
                 "ImageData");
}

TEST(Garbage, EveryExtension) {
  ScratchDir dir("garbage");
  std::mt19937 rng(7);
  for (const char* ext : {".vtk", ".vti", ".nrrd", ".nhdr", ".pvd"}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::string bytes(size_t(rng() % 3000), '\0');
      for (char& c : bytes) c = char(rng());
      // Also garbage behind a valid magic, so the parsers get past the first line.
      if (trial % 2)
        bytes = std::string(ext == std::string(".vtk")    ? "# vtk DataFile Version 3.0\n"
                            : ext == std::string(".nrrd") ? "NRRD0004\n"
                                                          : "<VTKFile type=\"") +
                bytes;
      const std::string name = absl::StrCat("g", trial, ext);
      const std::string path = dir.Write(name, bytes);
      absl::StatusOr<std::shared_ptr<field::TimeSeries>> r = OpenDataset(path, 1 << 20);
      ASSERT_FALSE(r.ok()) << name;
      EXPECT_NE(r.status().message().find(name), absl::string_view::npos) << r.status();
    }
    ExpectRejectedBy([](const std::string& p) { return OpenDataset(p, 1 << 20); }, dir,
                     absl::StrCat("empty", ext), "");
  }
  std::filesystem::create_directories(dir.File("folder.vti"));
  const absl::StatusOr<field::Snapshot> folder = ReadSnapshot(dir.File("folder.vti"));
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.status().message().find("folder.vti"), absl::string_view::npos);
  const absl::StatusOr<field::Snapshot> missing = ReadSnapshot("/no/such/file.vti");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("/no/such/file.vti"), absl::string_view::npos);
}

// Random byte flips in every kind of fixture: the readers may accept or reject the result,
// but must not crash (run under ASan/UBSan to make that a strong check).
TEST(Garbage, RandomMutationsNeverCrash) {
  ScratchDir dir("mutate");
  std::mt19937 rng(11);
  for (const char* name : {"legacy_binary.vtk", "legacy_ascii.vtk", "image_appended_zlib_u64.vti",
                           "image_binary_zlib_u32.vti", "image_appended_b64_raw_u32.vti",
                           "image_ascii.vti", "vector_raw.nrrd", "scalar_gzip.nrrd"}) {
    const std::string good = ReadAll(FixturePath(name));
    const std::string ext = std::filesystem::path(name).extension().string();
    int rejected = 0;
    for (int trial = 0; trial < 40; ++trial) {
      std::string bad = good;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= char(1 + rng() % 255);
      const std::string path = dir.Write(absl::StrCat("m", trial, ext), bad);
      absl::StatusOr<field::Snapshot> r = ReadSnapshot(path);
      if (!r.ok()) {
        ++rejected;
        EXPECT_NE(r.status().message().find(path), absl::string_view::npos) << r.status();
      } else {
        EXPECT_TRUE(r->Validate().ok());
      }
    }
    EXPECT_GT(rejected, 0) << name;
  }
}

TEST(Garbage, DeepXmlNesting) {
  ScratchDir dir("deep");
  std::string deep = "<VTKFile type=\"ImageData\">";
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  ExpectRejected(dir, "deep.vti", deep, "nested");
}

TEST(BadPvd, DuplicatesMissingFilesAndBadTimes) {
  ScratchDir dir("pvd");
  const std::string step = dir.Write("s.vti", ReadAll(FixturePath("image_ascii.vti")));
  auto pvd = [](const std::string& entries) {
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
           "<Collection>\n" +
           entries + "</Collection>\n</VTKFile>\n";
  };
  auto read = [](const std::string& p) { return ReadPvd(p); };
  ExpectRejectedBy(read, dir, "dup.pvd",
                   pvd("<DataSet timestep=\"1\" file=\"s.vti\"/>\n"
                       "<DataSet timestep=\"1\" file=\"s.vti\"/>\n"),
                   "timestep 1");
  ExpectRejectedBy(read, dir, "missing.pvd", pvd("<DataSet timestep=\"1\" file=\"nope.vti\"/>\n"),
                   "nope.vti");
  ExpectRejectedBy(read, dir, "badtime.pvd", pvd("<DataSet timestep=\"soon\" file=\"s.vti\"/>\n"),
                   "soon");
  ExpectRejectedBy(read, dir, "empty.pvd", pvd(""), "no <DataSet>");
  ExpectRejectedBy(read, dir, "unclosed.pvd", "<VTKFile type=\"Collection\"><Collection><DataSet");
}

}  // namespace
}  // namespace clearflow::io
