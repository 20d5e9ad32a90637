// Mesh file reading (through CGAL, behind a structural pre-scan) and writing (own small writers).
//
// Why a pre-scan: CGAL's readers trust the counts in a file header (OFF resizes its arrays to the
// declared vertex count, PLY resizes a list to its declared length), so a corrupt count would allocate
// terabytes (and under AddressSanitizer abort the process). The pre-scan checks every count against
// what the file can actually hold before CGAL sees it, so memory stays proportional to the file size.
#include "graspq/objects/mesh_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "assimp_reader.h"
#include "cgal_backend.h"
#include "graspq/common/error.h"

namespace graspq::objects {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  GRASPQ_THROW_UNLESS(in.good(), "mesh file '", path, "': cannot be opened");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Splits text into lines without '\r'; comments (from '#') removed.
std::vector<std::string> Lines(const std::string& text, std::size_t begin, std::size_t end) {
  std::vector<std::string> lines;
  std::size_t i = begin;
  while (i < end) {
    std::size_t j = text.find('\n', i);
    if (j == std::string::npos || j > end) j = end;
    std::string line = text.substr(i, j - i);
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    lines.push_back(std::move(line));
    i = j + 1;
  }
  return lines;
}

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

bool ParseCount(const std::string& token, unsigned long long* value) {
  if (token.empty() || token.size() > 19) return false;
  for (char c : token) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  *value = std::stoull(token);
  return true;
}

// ---- OFF (ASCII): header, nv vertex lines, nf face lines "k i0 .. ik-1 [colour]" ----
void PrescanOff(const std::string& path, const std::string& text) {
  const auto lines = Lines(text, 0, text.size());
  std::vector<std::string> tokens;  // header tokens: keyword and the three counts
  std::size_t line = 0;
  for (; line < lines.size() && tokens.size() < 4; ++line) {
    for (auto& t : Tokens(lines[line])) {
      if (tokens.size() < 4) tokens.push_back(t);
    }
  }
  GRASPQ_THROW_UNLESS(!tokens.empty(), "OFF file '", path, "': empty file");
  const std::string key = tokens[0];
  GRASPQ_THROW_UNLESS(key.size() >= 3 && key.compare(key.size() - 3, 3, "OFF") == 0, "OFF file '",
                      path, "': first word is '", key, "', expected OFF (or COFF, NOFF, ...)");
  GRASPQ_THROW_UNLESS(key.find("n") == std::string::npos && key.find("4") == std::string::npos,
                      "OFF file '", path, "': '", key, "' (higher-dimensional OFF) is not supported");
  GRASPQ_THROW_UNLESS(tokens.size() < 2 || tokens[1] != "BINARY", "OFF file '", path,
                      "': binary OFF is not supported; convert it to ASCII OFF, PLY or STL");
  GRASPQ_THROW_UNLESS(tokens.size() == 4, "OFF file '", path,
                      "': header ends before the vertex, face and edge counts");
  unsigned long long nv = 0, nf = 0, ne = 0;
  GRASPQ_THROW_UNLESS(ParseCount(tokens[1], &nv) && ParseCount(tokens[2], &nf) &&
                          ParseCount(tokens[3], &ne),
                      "OFF file '", path, "': counts '", tokens[1], " ", tokens[2], " ", tokens[3],
                      "' are not non-negative integers");
  // Every remaining non-empty line is one vertex or one face.
  std::vector<std::size_t> body;
  for (std::size_t i = line; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t\f\v") != std::string::npos) body.push_back(i);
  }
  GRASPQ_THROW_UNLESS(nv <= body.size() && nf <= body.size() - nv, "OFF file '", path,
                      "': header declares ", nv, " vertices and ", nf, " faces but the file has only ",
                      body.size(), " data lines (truncated or corrupt)");
  for (unsigned long long v = 0; v < nv; ++v) {
    const auto t = Tokens(lines[body[v]]);
    GRASPQ_THROW_UNLESS(t.size() >= 3, "OFF file '", path, "': line ", body[v] + 1,
                        ": vertex ", v, " has fewer than 3 coordinates");
  }
  for (unsigned long long f = 0; f < nf; ++f) {
    const std::size_t l = body[nv + f];
    const auto t = Tokens(lines[l]);
    unsigned long long k = 0;
    GRASPQ_THROW_UNLESS(!t.empty() && ParseCount(t[0], &k) && k + 1 <= t.size(), "OFF file '", path,
                        "': line ", l + 1, ": face ", f,
                        " does not start with a vertex count followed by that many indices");
    for (unsigned long long j = 1; j <= k; ++j) {
      unsigned long long id = 0;
      GRASPQ_THROW_UNLESS(ParseCount(t[j], &id) && id < nv, "OFF file '", path, "': line ", l + 1,
                          ": face ", f, " has vertex index '", t[j], "' (vertices: ", nv, ")");
    }
  }
}

// ---- PLY: parse the header, then walk the body (ASCII tokens or binary) checking list sizes ----
int PlyTypeSize(const std::string& type) {
  static const char* const k1[] = {"char", "uchar", "int8", "uint8"};
  static const char* const k2[] = {"short", "ushort", "int16", "uint16"};
  static const char* const k4[] = {"int", "uint", "int32", "uint32", "float", "float32"};
  static const char* const k8[] = {"double", "float64"};
  for (const char* t : k1) if (type == t) return 1;
  for (const char* t : k2) if (type == t) return 2;
  for (const char* t : k4) if (type == t) return 4;
  for (const char* t : k8) if (type == t) return 8;
  return 0;
}

struct PlyProperty {
  bool list = false;
  std::string count_type, type, name;
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

double ReadBinary(const std::string& text, std::size_t pos, const std::string& type, bool big) {
  unsigned char b[8];
  const int n = PlyTypeSize(type);
  std::memcpy(b, text.data() + pos, n);
  if (big) std::reverse(b, b + n);
  auto is = [&](std::initializer_list<const char*> names) {
    for (const char* s : names) if (type == s) return true;
    return false;
  };
  if (is({"char", "int8"})) { std::int8_t v; std::memcpy(&v, b, 1); return v; }
  if (is({"uchar", "uint8"})) { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
  if (is({"short", "int16"})) { std::int16_t v; std::memcpy(&v, b, 2); return v; }
  if (is({"ushort", "uint16"})) { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
  if (is({"int", "int32"})) { std::int32_t v; std::memcpy(&v, b, 4); return v; }
  if (is({"uint", "uint32"})) { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
  if (is({"float", "float32"})) { float v; std::memcpy(&v, b, 4); return v; }
  double v;
  std::memcpy(&v, b, 8);
  return v;
}

void PrescanPly(const std::string& path, const std::string& text) {
  GRASPQ_THROW_UNLESS(text.compare(0, 3, "ply") == 0, "PLY file '", path,
                      "': does not start with 'ply'");
  const std::size_t end_header = text.find("end_header");
  GRASPQ_THROW_UNLESS(end_header != std::string::npos, "PLY file '", path,
                      "': no end_header line (truncated or corrupt)");
  std::size_t body = text.find('\n', end_header);
  GRASPQ_THROW_UNLESS(body != std::string::npos, "PLY file '", path, "': nothing after end_header");
  ++body;
  std::string format;
  std::vector<PlyElement> elements;
  for (const auto& line : Lines(text, 0, end_header)) {
    const auto t = Tokens(line);
    if (t.empty()) continue;
    if (t[0] == "format") {
      GRASPQ_THROW_UNLESS(t.size() >= 2, "PLY file '", path, "': bad format line");
      format = t[1];
    } else if (t[0] == "element") {
      PlyElement e;
      GRASPQ_THROW_UNLESS(t.size() == 3 && ParseCount(t[2], &e.count), "PLY file '", path,
                          "': bad element line '", line, "'");
      e.name = t[1];
      elements.push_back(e);
    } else if (t[0] == "property") {
      GRASPQ_THROW_UNLESS(!elements.empty(), "PLY file '", path, "': property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.list = true;
        p.count_type = t[2];
        p.type = t[3];
        p.name = t[4];
        GRASPQ_THROW_UNLESS(PlyTypeSize(p.count_type) > 0 && PlyTypeSize(p.type) > 0, "PLY file '",
                            path, "': unknown type in '", line, "'");
      } else {
        GRASPQ_THROW_UNLESS(t.size() == 3 && PlyTypeSize(t[1]) > 0, "PLY file '", path,
                            "': bad property line '", line, "'");
        p.type = t[1];
        p.name = t[2];
      }
      elements.back().properties.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  GRASPQ_THROW_UNLESS(ascii || big || format == "binary_little_endian", "PLY file '", path,
                      "': unknown format '", format, "'");
  const std::size_t size = text.size();
  if (ascii) {
    // Each element is at least one token per property; walk tokens.
    std::istringstream in(text.substr(body));
    for (const auto& e : elements) {
      for (unsigned long long i = 0; i < e.count; ++i) {
        for (const auto& p : e.properties) {
          std::string tok;
          GRASPQ_THROW_UNLESS(static_cast<bool>(in >> tok), "PLY file '", path, "': element '", e.name,
                              "' ", i, " of ", e.count, ": file ends early (truncated)");
          if (p.list) {
            unsigned long long k = 0;
            GRASPQ_THROW_UNLESS(ParseCount(tok, &k) && k <= size, "PLY file '", path, "': element '",
                                e.name, "' ", i, ": bad list length '", tok, "'");
            for (unsigned long long j = 0; j < k; ++j) {
              GRASPQ_THROW_UNLESS(static_cast<bool>(in >> tok), "PLY file '", path, "': element '",
                                  e.name, "' ", i, ": list ends early (truncated)");
            }
          }
        }
      }
    }
    return;
  }
  std::size_t pos = body;
  for (const auto& e : elements) {
    // Cheap bound first: every element takes at least one byte per property.
    GRASPQ_THROW_UNLESS(e.count <= size, "PLY file '", path, "': element '", e.name,
                        "' count ", e.count, " exceeds the file size ", size);
    for (unsigned long long i = 0; i < e.count; ++i) {
      for (const auto& p : e.properties) {
        if (p.list) {
          const int cs = PlyTypeSize(p.count_type);
          GRASPQ_THROW_UNLESS(pos + cs <= size, "PLY file '", path, "': element '", e.name, "' ", i,
                              ": file ends early (truncated)");
          const double k = ReadBinary(text, pos, p.count_type, big);
          pos += cs;
          GRASPQ_THROW_UNLESS(k >= 0 && k * PlyTypeSize(p.type) <= static_cast<double>(size - pos),
                              "PLY file '", path, "': element '", e.name, "' ", i,
                              ": list length ", k, " does not fit in the file (corrupt or truncated)");
          pos += static_cast<std::size_t>(k) * PlyTypeSize(p.type);
        } else {
          const int s = PlyTypeSize(p.type);
          GRASPQ_THROW_UNLESS(pos + s <= size, "PLY file '", path, "': element '", e.name, "' ", i,
                              ": file ends early (truncated)");
          pos += s;
        }
      }
    }
  }
}

// ---- STL: binary files must hold exactly 84 + 50·N bytes; floats must be finite ----
bool LooksAsciiStl(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (text.compare(i, 5, "solid") != 0) return false;
  // A binary file may start with "solid" too; ASCII ones contain "facet" and only text.
  const std::size_t probe = std::min<std::size_t>(text.size(), 4096);
  for (std::size_t k = 0; k < probe; ++k) {
    const unsigned char c = text[k];
    if (c == 0 || c > 127) return false;
  }
  return text.find("facet") != std::string::npos || text.find("endsolid") != std::string::npos;
}

void PrescanStl(const std::string& path, const std::string& text) {
  if (LooksAsciiStl(text)) {
    // CGAL's ASCII reader grows its arrays per facet: memory is bounded by the file; only check
    // that no coordinate is NaN/Inf (CGAL parses "nan" as a float on some systems).
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) {
      if (tok == "vertex") {
        for (int k = 0; k < 3; ++k) {
          std::string c;
          GRASPQ_THROW_UNLESS(static_cast<bool>(in >> c), "STL file '", path,
                              "': vertex line ends early (truncated)");
          const std::string l = Lower(c);
          GRASPQ_THROW_UNLESS(l.find("nan") == std::string::npos && l.find("inf") == std::string::npos,
                              "STL file '", path, "': non-finite vertex coordinate '", c, "'");
        }
      }
    }
    return;
  }
  GRASPQ_THROW_UNLESS(text.size() >= 84, "STL file '", path, "': ", text.size(),
                      " bytes is too short for a binary STL header (84 bytes) and it is not ASCII STL");
  std::uint32_t n = 0;
  std::memcpy(&n, text.data() + 80, 4);
  const unsigned long long expected = 84ull + 50ull * n;
  GRASPQ_THROW_UNLESS(expected == text.size(), "STL file '", path, "': binary STL declares ", n,
                      " triangles (", expected, " bytes) but the file has ", text.size(),
                      " bytes (truncated or corrupt)");
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int k = 3; k < 12; ++k) {  // skip the normal (3 floats), check the 9 vertex coordinates
      float v;
      std::memcpy(&v, text.data() + 84 + 50ull * t + 4 * k, 4);
      GRASPQ_THROW_UNLESS(std::isfinite(v), "STL file '", path, "': triangle ", t,
                          " has a non-finite coordinate (", v, ")");
    }
  }
}

}  // namespace

const char* MeshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj: return "obj";
    case MeshFormat::kStl: return "stl";
    case MeshFormat::kOff: return "off";
    case MeshFormat::kPly: return "ply";
    case MeshFormat::kDae: return "dae";
  }
  return "?";
}

MeshFormat MeshFormatFromPath(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  const std::string ext =
      (dot == std::string::npos || (slash != std::string::npos && dot < slash)) ? ""
                                                                                : Lower(path.substr(dot + 1));
  if (ext == "obj") return MeshFormat::kObj;
  if (ext == "stl") return MeshFormat::kStl;
  if (ext == "off") return MeshFormat::kOff;
  if (ext == "ply") return MeshFormat::kPly;
  if (ext == "dae") return MeshFormat::kDae;
  throw InputError(::graspq::internal::Concat("mesh file '", path, "': unknown extension '", ext,
                                    "' (supported: .obj, .stl, .off, .ply, .dae)"));
}

PolygonSoup ReadPolygonSoup(const std::string& path, double scale) {
  GRASPQ_THROW_UNLESS(std::isfinite(scale) && scale > 0, "mesh file '", path, "': scale ", scale,
                      " must be finite and > 0");
  const MeshFormat format = MeshFormatFromPath(path);
  struct stat st {};
  GRASPQ_THROW_UNLESS(::stat(path.c_str(), &st) == 0, "mesh file '", path, "': does not exist");
  GRASPQ_THROW_UNLESS(S_ISREG(st.st_mode), "mesh file '", path, "': is not a regular file");
  const std::string text = Slurp(path);
  GRASPQ_THROW_UNLESS(text.find_first_not_of(" \t\r\n") != std::string::npos, "mesh file '", path,
                      "': file is empty");
  switch (format) {
    case MeshFormat::kOff: PrescanOff(path, text); break;
    case MeshFormat::kPly: PrescanPly(path, text); break;
    case MeshFormat::kStl: PrescanStl(path, text); break;
    case MeshFormat::kObj: break;  // CGAL's OBJ reader grows per line: memory bounded by the file
    case MeshFormat::kDae: break;  // XML: Assimp's reader allocates per element read
  }
  PolygonSoup soup;
  std::string error;
  const bool read = format == MeshFormat::kDae ? internal::AssimpReadPolygonSoup(path, &soup, &error)
                                               : internal::CgalReadPolygonSoup(path, format, &soup, &error);
  GRASPQ_THROW_UNLESS(read, "mesh file '", path, "': cannot be read as ", Lower(MeshFormatName(format)), ": ",
                      error);
  GRASPQ_THROW_UNLESS(!soup.polygons.empty(), "mesh file '", path, "': empty mesh (",
                      soup.points.size(), " vertices, no faces)");
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    GRASPQ_THROW_UNLESS(soup.points[i].allFinite(), "mesh file '", path, "': vertex ", i,
                        " has a non-finite coordinate (", soup.points[i].transpose(), ")");
    soup.points[i] *= scale;
    GRASPQ_THROW_UNLESS(soup.points[i].allFinite(), "mesh file '", path, "': vertex ", i,
                        " overflows when scaled by ", scale);
  }
  const int nv = static_cast<int>(soup.points.size());
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    GRASPQ_THROW_UNLESS(poly.size() >= 3, "mesh file '", path, "': face ", f, " has ", poly.size(),
                        " vertices (needs at least 3)");
    for (int id : poly) {
      GRASPQ_THROW_UNLESS(id >= 0 && id < nv, "mesh file '", path, "': face ", f,
                          " refers to vertex ", id, " but the file has ", nv, " vertices");
    }
  }
  return soup;
}

void WriteMesh(const std::string& path, const TriangleMesh& mesh, double scale) {
  GRASPQ_THROW_UNLESS(std::isfinite(scale) && scale > 0, "WriteMesh '", path, "': scale ", scale,
                      " must be finite and > 0");
  const MeshFormat format = MeshFormatFromPath(path);
  GRASPQ_THROW_UNLESS(format != MeshFormat::kDae, "WriteMesh '", path,
                      "': COLLADA is read only (write .obj, .stl, .off or .ply)");
  std::ofstream out(path, std::ios::binary);
  GRASPQ_THROW_UNLESS(out.good(), "WriteMesh: cannot open '", path, "' for writing");
  out.precision(9);
  const double inv = 1.0 / scale;
  switch (format) {
    case MeshFormat::kDae: break;  // rejected above
    case MeshFormat::kObj:
      out << "# graspq mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
          << " triangles\n";
      for (const auto& v : mesh.vertices) out << "v " << v.x() * inv << ' ' << v.y() * inv << ' ' << v.z() * inv << '\n';
      for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
      break;
    case MeshFormat::kOff:
      out << "OFF\n" << mesh.vertices.size() << ' ' << mesh.triangles.size() << " 0\n";
      for (const auto& v : mesh.vertices) out << v.x() * inv << ' ' << v.y() * inv << ' ' << v.z() * inv << '\n';
      for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
      break;
    case MeshFormat::kPly:
      out << "ply\nformat ascii 1.0\ncomment graspq mesh\nelement vertex " << mesh.vertices.size()
          << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
          << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (const auto& v : mesh.vertices) out << v.x() * inv << ' ' << v.y() * inv << ' ' << v.z() * inv << '\n';
      for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
      break;
    case MeshFormat::kStl: {
      char header[80] = {};
      std::strncpy(header, "graspq binary STL", sizeof(header) - 1);
      out.write(header, 80);
      const std::uint32_t n = static_cast<std::uint32_t>(mesh.triangles.size());
      out.write(reinterpret_cast<const char*>(&n), 4);
      for (const auto& t : mesh.triangles) {
        const Eigen::Vector3d& a = mesh.vertices[t[0]];
        const Eigen::Vector3d& b = mesh.vertices[t[1]];
        const Eigen::Vector3d& c = mesh.vertices[t[2]];
        const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
        float f[12];
        for (int k = 0; k < 3; ++k) {
          f[k] = static_cast<float>(nrm[k]);
          f[3 + k] = static_cast<float>(a[k] * inv);
          f[6 + k] = static_cast<float>(b[k] * inv);
          f[9 + k] = static_cast<float>(c[k] * inv);
        }
        out.write(reinterpret_cast<const char*>(f), sizeof(f));
        const std::uint16_t attr = 0;
        out.write(reinterpret_cast<const char*>(&attr), 2);
      }
      break;
    }
  }
  out.flush();
  GRASPQ_THROW_UNLESS(out.good(), "WriteMesh: writing '", path, "' failed");
}

}  // namespace graspq::objects
