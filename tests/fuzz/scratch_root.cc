#include "tests/fuzz/scratch_root.h"

#include <unistd.h>
#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "absl/strings/str_cat.h"

namespace clearflow::fuzz {
namespace {

std::string FloatRamp() {
  std::string bytes;
  for (int i = 0; i < 24; ++i) {
    const float v = float(i);
    char b[4];
    std::memcpy(b, &v, 4);  // the hosts we fuzz on are little-endian, as the headers say
    bytes.append(b, 4);
  }
  return bytes;
}

// A gzip (RFC 1952) member: what `gzip` writes, which the NRRD reader inflates.
std::string Gzip(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  std::string out(deflateBound(&z, uLong(in.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate failed");
  return out;
}

std::string Step(double time) {
  return absl::StrCat(
      "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<ImageData WholeExtent=\"0 1 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
      "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
      "format=\"ascii\">",
      time,
      "</DataArray></FieldData>\n"
      "<Piece Extent=\"0 1 0 1 0 1\"><PointData>\n"
      "<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      "1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0\n"
      "</DataArray>\n"
      "</PointData></Piece></ImageData></VTKFile>\n");
}

}  // namespace

ScratchRoot& ScratchRoot::Get() {
  static ScratchRoot root;
  return root;
}

ScratchRoot::ScratchRoot() {
  const std::filesystem::path base = std::filesystem::temp_directory_path();
  std::string pattern = (base / absl::StrCat("clearflow-fuzz-", getpid(), "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  root_ = std::filesystem::canonical(pattern).string();  // the scope compares canonical paths
  const std::string ramp = FloatRamp();
  Write(kRawData, ramp);
  Write(kGzipData, Gzip(ramp));
  Write("step_0.vti", Step(0.0));
  Write("step_1.vti", Step(0.5));
  absl::StatusOr<io::FileScope> scope = io::FileScope::InsideRoot(root_);
  if (!scope.ok()) throw std::runtime_error(std::string(scope.status().message()));
  scope_ = *scope;
}

ScratchRoot::~ScratchRoot() {
  std::error_code ec;
  std::filesystem::remove_all(root_, ec);
}

std::string ScratchRoot::Write(const std::string& name, absl::string_view bytes) const {
  const std::string path = (std::filesystem::path(root_) / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

}  // namespace clearflow::fuzz
