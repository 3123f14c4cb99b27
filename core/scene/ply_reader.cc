// PLY: the header is parsed and checked here, then CGAL::IO::read_PLY reads
// the data. CGAL 5.5 trusts the header: it loops over each declared element
// count even after the data ran out, resizes each list to the count read
// from the file, dereferences a null pointer when x/y/z or a halfedge's
// source/target have an unexpected type (a CGAL_assertion, compiled out in
// release builds), and skips unknown property types without accounting for
// their bytes. So only headers whose every element and property CGAL
// handles safely reach it.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/quote.h"
#include "core/scene/mesh_import_internal.h"

namespace samp::scene::internal {
namespace {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyType {
  std::string_view name;
  std::string_view alias;
  int bytes;
  bool is_float;
  bool is_signed;
};

// The names CGAL's PLY_reader knows, with their sizes.
constexpr std::array<PlyType, 8> kTypes = {{
    {"char", "int8", 1, false, true},
    {"uchar", "uint8", 1, false, false},
    {"short", "int16", 2, false, true},
    {"ushort", "uint16", 2, false, false},
    {"int", "int32", 4, false, true},
    {"uint", "uint32", 4, false, false},
    {"float", "float32", 4, true, true},
    {"double", "float64", 8, true, true},
}};

const PlyType* FindType(std::string_view name) {
  for (const PlyType& t : kTypes) {
    if (t.name == name || t.alias == name) return &t;
  }
  return nullptr;
}

struct PlyProperty {
  std::string name;
  const PlyType* type = nullptr;        // scalar type, or list entry type
  const PlyType* count_type = nullptr;  // non-null for lists
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;

  const PlyProperty* Find(std::string_view property) const {
    for (const PlyProperty& p : properties) {
      if (p.name == property) return &p;
    }
    return nullptr;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t data_offset = 0;
};

absl::Status ParseProperty(std::string_view line, PlyElement* element) {
  std::string_view type, name;
  if (!NextToken(&line, &type) || !NextToken(&line, &name)) {
    return absl::InvalidArgumentError("a property line needs a type and a name");
  }
  PlyProperty property;
  if (type == "list") {
    const std::string_view count_type = name;
    std::string_view entry_type;
    if (!NextToken(&line, &entry_type) || !NextToken(&line, &name)) {
      return absl::InvalidArgumentError("a list property needs a count type, entry type and name");
    }
    property.count_type = FindType(count_type);
    if (property.count_type == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrFormat("list property %s has unknown count type %s", QuoteForError(name),
                          QuoteForError(count_type)));
    }
    // CGAL allocates a list before reading its entries; a 32-bit or signed
    // count would let one item request gigabytes.
    if (property.count_type->is_float || property.count_type->is_signed ||
        property.count_type->bytes > 2) {
      return absl::InvalidArgumentError(
          absl::StrFormat("list property %s has count type %s; only uchar and ushort are supported",
                          QuoteForError(name), QuoteForError(count_type)));
    }
    type = entry_type;
  }
  property.type = FindType(type);
  if (property.type == nullptr) {
    return absl::InvalidArgumentError(absl::StrFormat("property %s has unknown type %s",
                                                      QuoteForError(name), QuoteForError(type)));
  }
  property.name = std::string(name);
  if (element->Find(property.name) != nullptr) {
    return absl::InvalidArgumentError(absl::StrFormat("element %s has two properties named %s",
                                                      QuoteForError(element->name),
                                                      QuoteForError(property.name)));
  }
  element->properties.push_back(std::move(property));
  return absl::OkStatus();
}

absl::Status ParseHeader(std::string_view bytes, PlyHeader* header) {
  LineReader reader(bytes);
  std::string_view line, token;
  if (!reader.NextLine(&line) || !NextToken(&line, &token) || token != "ply") {
    return absl::InvalidArgumentError("the file does not start with 'ply'");
  }
  std::string_view tag, format, version;
  if (!reader.NextLine(&line) || !NextToken(&line, &tag) || tag != "format" ||
      !NextToken(&line, &format) || !NextToken(&line, &version)) {
    return absl::InvalidArgumentError("line 2 must be 'format <type> <version>'");
  }
  if (format == "ascii") {
    header->format = PlyFormat::kAscii;
  } else if (format == "binary_little_endian") {
    header->format = PlyFormat::kBinaryLittleEndian;
  } else if (format == "binary_big_endian") {
    header->format = PlyFormat::kBinaryBigEndian;
  } else {
    return absl::InvalidArgumentError(absl::StrFormat("unknown format %s", QuoteForError(format)));
  }
  while (reader.NextLine(&line)) {
    const size_t n = reader.line_number();
    std::string_view keyword;
    if (!NextToken(&line, &keyword)) {
      return absl::InvalidArgumentError(absl::StrFormat("header line %d is empty", n));
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      header->data_offset = std::min(reader.offset(), bytes.size());
      return absl::OkStatus();
    }
    if (keyword == "element") {
      std::string_view name, count;
      PlyElement element;
      if (!NextToken(&line, &name) || !NextToken(&line, &count) ||
          !ParseUint64(count, &element.count)) {
        return absl::InvalidArgumentError(
            absl::StrFormat("header line %d: expected 'element <name> <count>'", n));
      }
      element.name = std::string(name);
      header->elements.push_back(std::move(element));
      continue;
    }
    if (keyword == "property") {
      if (header->elements.empty()) {
        return absl::InvalidArgumentError(
            absl::StrFormat("header line %d: property before any element", n));
      }
      absl::Status s = ParseProperty(line, &header->elements.back());
      if (!s.ok()) return WithContext(s, absl::StrFormat("header line %d", n));
      continue;
    }
    return absl::InvalidArgumentError(
        absl::StrFormat("header line %d: unknown keyword %s", n, QuoteForError(keyword)));
  }
  return absl::InvalidArgumentError("the header has no 'end_header' line");
}

bool IsVertexElement(const PlyElement& e) { return e.name == "vertex" || e.name == "vertices"; }
bool IsFaceElement(const PlyElement& e) { return e.name == "face" || e.name == "faces"; }

// Rejects what CGAL's reader would mis-handle (see the file comment) and
// checks the declared counts against the limits and the data size.
absl::Status CheckHeader(const PlyHeader& header, size_t data_bytes, const ImportLimits& limits) {
  uint64_t vertices = 0, faces = 0, min_data_bytes = 0;
  for (const PlyElement& e : header.elements) {
    if (IsVertexElement(e)) {
      for (const char* axis : {"x", "y", "z"}) {
        const PlyProperty* p = e.Find(axis);
        if (p == nullptr || p->count_type != nullptr || !p->type->is_float) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "element %s needs a float or double property '%s'", QuoteForError(e.name), axis));
        }
      }
      vertices += e.count;
      if (vertices > limits.max_vertices) {
        return absl::ResourceExhaustedError(absl::StrFormat(
            "header declares %d vertices, over the limit of %d", vertices, limits.max_vertices));
      }
    } else if (IsFaceElement(e)) {
      bool has_indices = false;
      for (const char* name : {"vertex_indices", "vertex_index"}) {
        const PlyProperty* p = e.Find(name);
        has_indices |=
            p != nullptr && p->count_type != nullptr && p->type->bytes == 4 && !p->type->is_float;
      }
      if (!has_indices) {
        return absl::InvalidArgumentError(
            absl::StrFormat("element %s needs a list property 'vertex_indices' of int or uint",
                            QuoteForError(e.name)));
      }
      faces += e.count;
      if (faces > limits.max_triangles) {
        return absl::ResourceExhaustedError(
            absl::StrFormat("header declares %d faces, over the limit of %d triangles", faces,
                            limits.max_triangles));
      }
    } else if (e.name == "halfedge") {
      for (const char* name : {"source", "target"}) {
        const PlyProperty* p = e.Find(name);
        if (p != nullptr && (p->count_type != nullptr || p->type->name != "uint")) {
          return absl::InvalidArgumentError(
              absl::StrFormat("halfedge property %s must be uint", QuoteForError(name)));
        }
      }
    }
    if (e.count == 0) continue;
    if (e.properties.empty()) {
      return absl::InvalidArgumentError(absl::StrFormat("element %s has %d items but no properties",
                                                        QuoteForError(e.name), e.count));
    }
    // Every item needs some bytes: at least its scalars and list counts in
    // binary, a digit and a separator per value in ASCII. Checking the sum
    // against the data size bounds CGAL's loops by the input size.
    uint64_t item_bytes = 0;
    for (const PlyProperty& p : e.properties) {
      if (header.format == PlyFormat::kAscii) {
        item_bytes += 2;
      } else {
        item_bytes += p.count_type != nullptr ? p.count_type->bytes : p.type->bytes;
      }
    }
    if (e.count > data_bytes || e.count * item_bytes > data_bytes + 1 ||
        min_data_bytes + e.count * item_bytes > data_bytes + 1) {
      return absl::InvalidArgumentError(
          absl::StrFormat("header declares %d %s items, more than the %d bytes of data can hold",
                          e.count, QuoteForError(e.name), data_bytes));
    }
    min_data_bytes += e.count * item_bytes;
  }
  if (vertices == 0 || faces == 0) {
    return absl::InvalidArgumentError("the file declares no vertices or no faces");
  }
  return absl::OkStatus();
}

// A list's count as stored in binary data (uchar or ushort, CheckHeader's
// only count types).
uint64_t BinaryCount(const unsigned char* p, int bytes, bool big_endian) {
  if (bytes == 1) return p[0];
  return big_endian ? (uint64_t{p[0]} << 8) | p[1] : (uint64_t{p[1]} << 8) | p[0];
}

// Walks the data as the header lays it out and checks that it holds every
// item, each list with all the entries its count declares. CGAL resizes a
// list to its count before it reads the entries, so without this a count
// near the end of the data (up to 65,535 for ushort) allocates entries the
// file never carries: 368 bytes held 200 KB. Linear in the data: every
// value takes at least a byte (a token in ASCII).
absl::Status CheckData(const PlyHeader& header, std::string_view data) {
  auto truncated = [](const PlyElement& e, uint64_t item, const PlyProperty& p) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "the data does not match the header: it ends inside %s item %d, property %s "
        "(truncated, or a list count larger than its entries)",
        QuoteForError(e.name), item, QuoteForError(p.name)));
  };
  if (header.format == PlyFormat::kAscii) {
    LineReader reader(data);
    std::string_view line;
    auto next = [&](std::string_view* token) {
      while (!NextToken(&line, token)) {
        if (!reader.NextLine(&line)) return false;
      }
      return true;
    };
    std::string_view token;
    for (const PlyElement& e : header.elements) {
      for (uint64_t item = 0; item < e.count; ++item) {
        for (const PlyProperty& p : e.properties) {
          if (!next(&token)) return truncated(e, item, p);
          uint64_t entries = 0;
          if (p.count_type != nullptr && !ParseUint64(token, &entries)) {
            return absl::InvalidArgumentError(absl::StrFormat(
                "the data does not match the header: %s item %d: list %s has count %s, not a "
                "whole number",
                QuoteForError(e.name), item, QuoteForError(p.name), QuoteForError(token)));
          }
          for (uint64_t k = 0; k < entries; ++k) {
            if (!next(&token)) return truncated(e, item, p);
          }
        }
      }
    }
    return absl::OkStatus();
  }
  const bool big_endian = header.format == PlyFormat::kBinaryBigEndian;
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  size_t pos = 0;
  for (const PlyElement& e : header.elements) {
    for (uint64_t item = 0; item < e.count; ++item) {
      for (const PlyProperty& p : e.properties) {
        uint64_t need = p.type->bytes;
        if (p.count_type != nullptr) {
          if (data.size() - pos < static_cast<size_t>(p.count_type->bytes)) {
            return truncated(e, item, p);
          }
          need = BinaryCount(bytes + pos, p.count_type->bytes, big_endian) * p.type->bytes;
          pos += p.count_type->bytes;
        }
        if (data.size() - pos < need) return truncated(e, item, p);
        pos += need;
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<TriangleMesh> ReadPly(std::string_view bytes, const ImportLimits& limits) {
  PlyHeader header;
  if (absl::Status s = ParseHeader(bytes, &header); !s.ok()) return WithContext(s, "PLY");
  const size_t data_bytes = bytes.size() - header.data_offset;
  if (absl::Status s = CheckHeader(header, data_bytes, limits); !s.ok()) {
    return WithContext(s, "PLY");
  }
  if (absl::Status s = CheckData(header, bytes.substr(header.data_offset)); !s.ok()) {
    return WithContext(s, "PLY");
  }
  PlySoup soup;
  if (!ReadPlyWithCgal(bytes, &soup)) {
    return absl::InvalidArgumentError(
        "PLY: the data does not match the header (truncated, or a value of the wrong type)");
  }
  MeshBuilder builder(limits);
  for (const auto& p : soup.points) {
    absl::Status s = builder.AddVertex(p[0], p[1], p[2]);
    if (!s.ok()) return WithContext(s, "PLY");
  }
  std::vector<uint64_t> polygon;
  for (size_t f = 0; f < soup.polygons.size(); ++f) {
    polygon.assign(soup.polygons[f].begin(), soup.polygons[f].end());
    absl::Status s = builder.AddPolygon(polygon);
    if (!s.ok()) return WithContext(s, absl::StrFormat("PLY face %d", f));
  }
  absl::StatusOr<TriangleMesh> mesh = std::move(builder).Finish();
  if (!mesh.ok()) return WithContext(mesh.status(), "PLY");
  return mesh;
}

}  // namespace samp::scene::internal
