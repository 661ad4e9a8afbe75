#include "common/io/pvd_reader.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/io/byte_cursor.h"
#include "common/io/xml_parser.h"

namespace clearflow::io {

absl::StatusOr<std::vector<PvdEntry>> ParsePvd(absl::string_view bytes, const std::string& path,
                                               const FileScope& scope) {
  const std::string name = scope.Name(path);  // how messages call the .pvd
  absl::StatusOr<XmlDocument> doc = ParseXml(bytes, name);
  if (!doc.ok()) return doc.status();
  const XmlElement& root = doc->root;
  const std::string* type = root.Attribute("type");
  if (root.name != "VTKFile" || !type || *type != "Collection")
    return FileError(name, root.offset, "expected <VTKFile type=\"Collection\">");
  const XmlElement* collection = root.Child("Collection");
  if (!collection) return FileError(name, root.offset, "VTKFile has no <Collection>");
  struct Located {
    PvdEntry entry;
    std::string file;  // as written
    size_t offset;
  };
  std::vector<Located> all;
  std::set<int> parts;
  for (const XmlElement* ds : collection->ChildrenNamed("DataSet")) {
    PvdEntry e;
    const std::string* t = ds->Attribute("timestep");
    const std::string* file = ds->Attribute("file");
    if (!file || file->empty())
      return FileError(name, ds->offset, "<DataSet> has no file attribute");
    if (!t) {
      // ParaView writes timestep for every entry of a series; a lone entry may omit it.
      e.time = 0.0;
    } else if (!absl::SimpleAtod(*t, &e.time) || !std::isfinite(e.time)) {
      return FileError(name, ds->offset,
                       absl::StrCat("<DataSet> timestep=\"", *t, "\" is not a finite number"));
    }
    if (const std::string* p = ds->Attribute("part"); p && !p->empty()) {
      if (!absl::SimpleAtoi(*p, &e.part) || e.part < 0)
        return FileError(name, ds->offset,
                         absl::StrCat("<DataSet> part=\"", *p, "\" must be an integer >= 0"));
    }
    parts.insert(e.part);
    all.push_back({std::move(e), *file, ds->offset});
  }
  if (all.empty()) return FileError(name, collection->offset, "<Collection> has no <DataSet>");
  const int keep = parts.count(0) ? 0 : *parts.begin();
  if (parts.size() > 1 && !parts.count(0))
    return FileError(name, collection->offset,
                     "the collection has several parts but no part 0; which to read is ambiguous");
  std::vector<Located> kept;
  for (Located& l : all)
    if (l.entry.part == keep) kept.push_back(std::move(l));
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Located& a, const Located& b) { return a.entry.time < b.entry.time; });
  std::vector<PvdEntry> out;
  for (size_t i = 0; i < kept.size(); ++i) {
    if (i > 0 && kept[i].entry.time == kept[i - 1].entry.time)
      return FileError(
          name, kept[i].offset,
          absl::StrCat("two DataSets of part ", keep, " have timestep ", kept[i].entry.time, " (",
                       scope.Quote(kept[i - 1].file), " and ", scope.Quote(kept[i].file), ")"));
    // Every step goes through the scope: confined, it must resolve inside the data root.
    absl::StatusOr<std::string> resolved = scope.Resolve(path, kept[i].file);
    if (!resolved.ok())
      return absl::Status(resolved.status().code(),
                          absl::StrCat(name, ": byte ", kept[i].offset, ": <DataSet> file=",
                                       scope.Quote(kept[i].file), " ",
                                       resolved.status().message()));
    kept[i].entry.path = *std::move(resolved);
    out.push_back(std::move(kept[i].entry));
  }
  return out;
}

absl::StatusOr<std::vector<PvdEntry>> ReadPvd(const std::string& path, const FileScope& scope) {
  absl::StatusOr<std::string> bytes = scope.ReadBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ParsePvd(*bytes, path, scope);
}

}  // namespace clearflow::io
