// Over 500 lines: one pipeline from a mesh file to a Workpiece (checks, import, convex pieces).
#include "sim/scene/workpiece.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;
using core::Vec3;

// ---- 3-D convex hull (incremental; meshes of parts are small) ----

struct HullFace {
  std::array<int, 3> v;
  Vec3 normal;
  double offset = 0.0;  // normal . x = offset on the plane
  bool alive = true;
};

HullFace MakeFace(const std::vector<Vec3>& p, int a, int b, int c) {
  HullFace f;
  f.v = {a, b, c};
  f.normal = (p[b] - p[a]).cross(p[c] - p[a]);
  const double len = f.normal.norm();
  if (len > 0.0) f.normal /= len;
  f.offset = f.normal.dot(p[a]);
  return f;
}

double Extent(const std::vector<Vec3>& points) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

std::vector<std::array<int, 3>> ConvexHull3(const std::vector<Vec3>& p) {
  const int n = static_cast<int>(p.size());
  if (n < 4) return {};
  const double eps = 1e-9 * std::max(Extent(p), 1e-12);
  // Initial tetrahedron: two far points, the farthest from their line, the farthest
  // from their plane.
  int i0 = 0, i1 = -1, i2 = -1, i3 = -1;
  double best = eps;
  for (int i = 1; i < n; ++i) {
    if ((p[i] - p[i0]).norm() > best) best = (p[i] - p[i0]).norm(), i1 = i;
  }
  if (i1 < 0) return {};
  best = eps * Extent(p);
  for (int i = 0; i < n; ++i) {
    const double d = (p[i] - p[i0]).cross(p[i1] - p[i0]).norm();
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0) return {};
  const Vec3 nrm = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  best = eps;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(nrm.dot(p[i] - p[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0) return {};

  std::vector<HullFace> faces;
  auto add_oriented = [&](int a, int b, int c, int inside) {
    HullFace f = MakeFace(p, a, b, c);
    if (f.normal.dot(p[inside]) - f.offset > 0.0) f = MakeFace(p, a, c, b);
    faces.push_back(f);
  };
  add_oriented(i0, i1, i2, i3);
  add_oriented(i0, i1, i3, i2);
  add_oriented(i0, i2, i3, i1);
  add_oriented(i1, i2, i3, i0);

  for (int q = 0; q < n; ++q) {
    if (q == i0 || q == i1 || q == i2 || q == i3) continue;
    // Faces that see q; their boundary (edges not shared by two visible faces) is the horizon.
    std::map<std::pair<int, int>, int> edge_count;
    bool any = false;
    for (HullFace& f : faces) {
      if (!f.alive || f.normal.dot(p[q]) - f.offset <= eps) continue;
      any = true;
      f.alive = false;
      for (int k = 0; k < 3; ++k) ++edge_count[{f.v[k], f.v[(k + 1) % 3]}];
    }
    if (!any) continue;
    for (const auto& [edge, count] : edge_count) {
      (void)count;
      // A horizon edge (a, b) has no visible twin (b, a); the new face keeps its direction.
      if (edge_count.count({edge.second, edge.first}) != 0) continue;
      faces.push_back(MakeFace(p, edge.first, edge.second, q));
    }
    faces.erase(
        std::remove_if(faces.begin(), faces.end(), [](const HullFace& f) { return !f.alive; }),
        faces.end());
  }
  std::vector<std::array<int, 3>> out;
  out.reserve(faces.size());
  for (const HullFace& f : faces) out.push_back(f.v);
  return out;
}

namespace {

// ---- piece checks ----

// Signed volume and first moment of a closed triangle mesh (divergence theorem).
void VolumeAndCentroid(const ConvexPiece& piece, double* volume, Vec3* moment) {
  *volume = 0.0;
  *moment = Vec3::Zero();
  for (const auto& t : piece.triangles) {
    const Vec3& a = piece.vertices[t[0]];
    const Vec3& b = piece.vertices[t[1]];
    const Vec3& c = piece.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    *volume += v;
    *moment += v * (a + b + c) / 4.0;
  }
}

bool IsConvex(const ConvexPiece& piece, double tolerance) {
  for (const auto& t : piece.triangles) {
    const Vec3& a = piece.vertices[t[0]];
    Vec3 normal = (piece.vertices[t[1]] - a).cross(piece.vertices[t[2]] - a);
    const double len = normal.norm();
    if (len <= 1e-15) continue;  // degenerate triangle: no plane to test
    normal /= len;
    for (const Vec3& v : piece.vertices) {
      if (normal.dot(v - a) > tolerance) return false;
    }
  }
  return true;
}

// Merges coincident vertices (STL repeats every corner) and drops unused ones.
void WeldVertices(ConvexPiece* piece, double tolerance) {
  std::vector<Vec3> unique;
  std::vector<int> remap(piece->vertices.size());
  const double cell = std::max(tolerance, 1e-15);
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  for (size_t i = 0; i < piece->vertices.size(); ++i) {
    const Vec3& v = piece->vertices[i];
    const std::array<long long, 3> key = {std::llround(v.x() / cell), std::llround(v.y() / cell),
                                          std::llround(v.z() / cell)};
    int found = -1;
    for (long long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int u : it->second) {
            if ((unique[u] - v).norm() <= tolerance) {
              found = u;
              break;
            }
          }
        }
    if (found < 0) {
      found = static_cast<int>(unique.size());
      unique.push_back(v);
      grid[key].push_back(found);
    }
    remap[i] = found;
  }
  std::vector<std::array<int, 3>> triangles;
  for (const auto& t : piece->triangles) {
    const std::array<int, 3> r = {remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
    triangles.push_back(r);
  }
  piece->vertices = std::move(unique);
  piece->triangles = std::move(triangles);
}

// Why the piece's triangles do not bound a solid, or "" when they do: every edge of a
// closed, consistently oriented surface is used by exactly two triangles, once in each
// direction. A hole, a fin or a flipped triangle leaves the volume, the mass and the
// inside of the piece undefined.
std::string ClosedSurfaceDefect(const ConvexPiece& piece) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : piece.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  const auto point = [&piece](int i) {
    const Vec3& v = piece.vertices[static_cast<size_t>(i)];
    std::ostringstream s;
    s.precision(6);
    s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    return s.str();
  };
  // The edge is named only once it is found at fault (formatting every edge's coordinates
  // cost more than the test itself).
  const auto name = [&point](const std::pair<int, int>& edge) {
    return "edge " + point(edge.first) + "-" + point(edge.second) + " m";
  };
  for (const auto& [edge, count] : directed) {
    if (count > 1) {
      return name(edge) + " is used by " + std::to_string(count) +
             " triangles in the same direction (a flipped triangle, or more than two "
             "triangles on one edge)";
    }
    if (directed.count({edge.second, edge.first}) == 0) {
      return name(edge) + " has a triangle on one side only (the surface has a hole)";
    }
  }
  return "";
}

// A piece that is exactly a rectangular box: 8 vertices v0 + {0,1}e1 + {0,1}e2 + {0,1}e3.
void DetectBox(ConvexPiece* piece, double tolerance) {
  const auto& v = piece->vertices;
  if (v.size() != 8) return;
  // Three mutually orthogonal edges from v0 (the nearest neighbours need not be edges:
  // a face diagonal can be shorter than the longest edge).
  const double ortho = 1e-6;
  Vec3 e1, e2, e3;
  bool found_edges = false;
  for (int a = 1; a < 8 && !found_edges; ++a)
    for (int b = a + 1; b < 8 && !found_edges; ++b)
      for (int c = b + 1; c < 8 && !found_edges; ++c) {
        const Vec3 x = v[a] - v[0], y = v[b] - v[0], z = v[c] - v[0];
        const double lx = x.norm(), ly = y.norm(), lz = z.norm();
        if (lx <= tolerance || ly <= tolerance || lz <= tolerance) continue;
        if (std::abs(x.dot(y)) <= ortho * lx * ly && std::abs(x.dot(z)) <= ortho * lx * lz &&
            std::abs(y.dot(z)) <= ortho * ly * lz) {
          e1 = x, e2 = y, e3 = z;
          found_edges = true;
        }
      }
  if (!found_edges) return;
  const double l1 = e1.norm(), l2 = e2.norm(), l3 = e3.norm();
  for (int mask = 0; mask < 8; ++mask) {
    const Vec3 corner = v[0] + ((mask & 1) ? e1 : Vec3::Zero()) + ((mask & 2) ? e2 : Vec3::Zero()) +
                        ((mask & 4) ? e3 : Vec3::Zero());
    bool found = false;
    for (const Vec3& w : v) found = found || (w - corner).norm() <= tolerance;
    if (!found) return;
  }
  Eigen::Matrix3d axes;
  axes.col(0) = e1 / l1;
  axes.col(1) = e2 / l2;
  axes.col(2) = axes.col(0).cross(axes.col(1));
  piece->is_box = true;
  piece->box_center = v[0] + 0.5 * (e1 + e2 + e3);
  piece->box_half_size = Vec3(0.5 * l1, 0.5 * l2, 0.5 * l3);
  piece->box_orientation = Eigen::Quaterniond(axes).normalized();
}

void CollectPieces(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                   double scale, std::vector<ConvexPiece>* pieces, std::vector<std::string>* names,
                   std::string* bad_face) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    ConvexPiece piece;
    piece.vertices.reserve(mesh.mNumVertices);
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      piece.vertices.emplace_back(scale * static_cast<double>(p.x),
                                  scale * static_cast<double>(p.y),
                                  scale * static_cast<double>(p.z));
    }
    // Polygons are fanned here rather than by aiProcess_Triangulate, which aborts the
    // process on some malformed PLY bodies (an assertion; found by fuzz/mesh_fuzz.cc).
    // A fan is exact for the convex faces of convex pieces; a non-convex face fails the
    // closed-surface and convexity checks below like any other defect.
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) continue;  // points and lines
      bool in_range = true;
      for (unsigned i = 0; i < face.mNumIndices; ++i) {
        in_range = in_range && face.mIndices[i] < mesh.mNumVertices;
      }
      if (!in_range) {
        *bad_face = "face " + std::to_string(f) + " of mesh " + std::to_string(k) +
                    " refers to a vertex beyond its " + std::to_string(mesh.mNumVertices);
        return;
      }
      for (unsigned i = 1; i + 1 < face.mNumIndices; ++i) {
        piece.triangles.push_back({static_cast<int>(face.mIndices[0]),
                                   static_cast<int>(face.mIndices[i]),
                                   static_cast<int>(face.mIndices[i + 1])});
      }
    }
    pieces->push_back(std::move(piece));
    names->push_back(mesh.mName.length > 0 ? mesh.mName.C_Str()
                                           : "mesh " + std::to_string(pieces->size() - 1));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    CollectPieces(scene, *node.mChildren[c], transform, scale, pieces, names, bad_face);
    if (!bad_face->empty()) return;
  }
}

// assimp 5.2.5's PLY reader never returns on an ASCII header without an `end_header` line
// (a truncated or damaged file; found by fuzz/mesh_fuzz.cc). Such files are refused before
// assimp sees them: a file named .ply or starting with the `ply` magic line must have one.
void CheckPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return;  // empty: assimp reports it
  const auto trimmed = [](std::string t) {
    const size_t b = t.find_first_not_of(" \t\r");
    const size_t e = t.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".ply" && trimmed(line) != "ply") return;
  bool ascii = false;
  // A second element of the same name (e.g. 'element face 2' then 'element face 5') makes
  // assimp 5.2.5 write past the face array it sized from the first (heap corruption;
  // found by mesh_fuzz): each element may be declared once.
  std::map<std::string, int> element_lines;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::string t = trimmed(line);
    if (t.rfind("format ascii", 0) == 0) ascii = true;
    std::istringstream words(t);
    std::string keyword, element;
    words >> keyword >> element;
    if (keyword == "element" && !element.empty()) {
      const auto [it, first] = element_lines.emplace(element, number);
      core::ThrowUnless(first, path + ": PLY header declares element '" + element +
                                   "' twice (lines " + std::to_string(it->second) + " and " +
                                   std::to_string(number) + ")");
    }
    if (t != "end_header") continue;
    // A file that ends on its end_header line (no line end, no data) made assimp 5.2.5
    // loop for ever when the header also held a line it did not understand (found by
    // mesh_fuzz): a mesh needs data, so such a file is refused whatever its header.
    core::ThrowUnless(!in.eof(), path +
                                     ": PLY file ends at its end_header line (no data after "
                                     "the header; truncated or damaged file)");
    // A NUL byte in an ASCII body makes assimp misread a vertex line and then fail an
    // assertion in its triangulation (abort; found by mesh_fuzz).
    const std::string body{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const size_t nul = ascii ? body.find('\0') : std::string::npos;
    core::ThrowUnless(nul == std::string::npos,
                      path + ": NUL byte in the body of an ASCII PLY file (" + std::to_string(nul) +
                          " bytes after end_header)");
    return;
  }
  throw core::InputError(path +
                         ": PLY header has no 'end_header' line (truncated or damaged file)");
}

// Element counts in a PLY ("element vertex N") or OFF ("V F E") header that the file
// cannot hold (every element takes at least one byte): assimp would allocate them all up
// front and run out of memory or time (an OFF face count of 4e19; found by
// fuzz/mesh_fuzz.cc).
void CheckHeaderCounts(const std::string& path) {
  std::error_code ec;
  const auto size = static_cast<long double>(fs::file_size(path, ec));
  if (ec) return;  // assimp reports an unreadable file
  const auto check = [&](const std::string& word, const char* what) {
    // assimp reads the leading digits (strtoul): so does this.
    const std::string token = word.substr(0, word.find_first_not_of("0123456789"));
    if (token.empty()) return;
    core::ThrowUnless(std::stold(token) <= size,
                      path + ": header declares " + token + " " + what + " in a file of " +
                          std::to_string(static_cast<long long>(size)) + " bytes");
  };
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string first, second, third;
    words >> first >> second >> third;
    if (first == "element") check(third, ("'" + second + "' elements").c_str());
    if (first == "end_header") break;
  }

  // OFF, read the way assimp 5.2.5's OFF reader reads its header: '#' lines are comments;
  // then an optional keyword, the prefixes ST, C, N, 4 and n (each optional, in that
  // order) and OFF, which the counts may follow without a space ("OFF4 433333333" declares
  // 4 vertices and 433,333,333 faces: assimp constructed all those faces, 7 GB; found by
  // mesh_fuzz); a dimension after an n prefix; then the vertex and the face count. The
  // keyword may be missing in a file named .off.
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  in.clear();
  in.seekg(0);
  std::string text(1 << 20, '\0');  // the header is in the first MiB unless comments fill it
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  size_t at = 0;
  const auto next_token = [&text, &at]() {
    const auto skip_space = [&]() {
      while (at < text.size() && std::strchr(" \t\r\n", text[at]) != nullptr && text[at] != '\0') {
        ++at;
      }
    };
    skip_space();
    while (at < text.size() && text[at] == '#') {
      while (at < text.size() && text[at] != '\n') ++at;
      skip_space();
    }
  };
  const auto take = [&text, &at](const char* prefix) {
    const size_t n = std::strlen(prefix);
    if (text.compare(at, n, prefix) != 0) return false;
    at += n;
    return true;
  };
  const auto digits = [&text, &at]() {
    const size_t begin = at;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') ++at;
    return text.substr(begin, at - begin);
  };
  next_token();
  take("ST");
  take("C");
  take("N");
  take("4");
  const bool dimension = take("n");
  if (!take("OFF") && ext != ".off") return;
  next_token();
  if (dimension) {
    digits();
    next_token();
  }
  const std::string vertices = digits();
  next_token();
  const std::string faces = digits();
  check(vertices, "vertices");
  check(faces, "faces");
}

constexpr double kMaxPartSize = 10.0;  // m, the largest extent of a workpiece

// 6 significant digits (as ostream prints): the wording of mesh errors is pinned by tests.
std::string FormatDouble(double x) { return core::FormatNumber(x, 6); }

// Reads the mesh file through `importer` (which owns the scene); throws for a bad unit
// scale, a missing file, a malformed header or an import error.
const aiScene& ImportMesh(const std::string& path, double unit_scale, Assimp::Importer& importer) {
  core::ThrowUnless(std::isfinite(unit_scale) && unit_scale > 0.0,
                    path + ": unit scale must be finite and > 0, got " + FormatDouble(unit_scale));
  std::error_code ec;
  core::ThrowUnless(fs::is_regular_file(path, ec), path + ": mesh file not found");
  CheckPlyHeader(path);
  CheckHeaderCounts(path);
  // ValidateDataStructure: a malformed file (e.g. PLY faces with missing or out of range
  // indices) is an import error. No aiProcess_Triangulate: it asserts (aborts the
  // process) on some malformed PLY bodies (found by fuzz/mesh_fuzz.cc); CollectPieces
  // fans the polygons instead.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw core::InputError(path + ": cannot read mesh file: " + importer.GetErrorString());
  }
  return *scene;
}

// The scene's meshes with triangles as the part's pieces (in metres); returns their names.
std::vector<std::string> CollectTrianglePieces(const aiScene& scene, const std::string& path,
                                               double unit_scale, Workpiece* part) {
  std::vector<std::string> names;
  aiMatrix4x4 identity;
  std::string bad_face;
  CollectPieces(scene, *scene.mRootNode, identity, unit_scale, &part->pieces, &names, &bad_face);
  core::ThrowUnless(bad_face.empty(), path + ": " + bad_face);
  // Pieces without triangles (points, lines) are dropped, with their names.
  for (size_t k = part->pieces.size(); k-- > 0;) {
    if (!part->pieces[k].triangles.empty()) continue;
    part->pieces.erase(part->pieces.begin() + static_cast<std::ptrdiff_t>(k));
    names.erase(names.begin() + static_cast<std::ptrdiff_t>(k));
  }
  core::ThrowUnless(!part->pieces.empty(), path + ": mesh file contains no triangles");
  return names;
}

// Keeps only the vertices the triangles use (the hull may drop interior ones).
void DropUnusedVertices(ConvexPiece* piece) {
  std::vector<int> used(piece->vertices.size(), -1);
  std::vector<Vec3> kept;
  for (auto& t : piece->triangles) {
    for (int& i : t) {
      if (used[i] < 0) used[i] = static_cast<int>(kept.size()), kept.push_back(piece->vertices[i]);
      i = used[i];
    }
  }
  piece->vertices = std::move(kept);
}

// Checks one piece (finite, solid, closed), orients it outwards, replaces a non-convex
// piece by its hull (with a warning in part->warnings), detects boxes; adds its volume
// and first moment.
void PreparePiece(ConvexPiece* piece, const std::string& label, bool single, Workpiece* part,
                  double* total_volume, Vec3* total_moment) {
  for (const Vec3& v : piece->vertices) {
    core::ThrowUnless(v.allFinite(), label + ": vertex coordinate is NaN or infinite");
  }
  const double extent = Extent(piece->vertices);
  const double tolerance = 1e-6 * extent;
  WeldVertices(piece, 1e-9 * extent);
  const auto hull = ConvexHull3(piece->vertices);
  core::ThrowUnless(!hull.empty(), label + ": the piece is flat or degenerate (zero volume)");
  const std::string defect = ClosedSurfaceDefect(*piece);
  core::ThrowUnless(defect.empty(), label + ": not a closed surface: " + defect +
                                        "; repair the mesh (each piece must be watertight)");

  double volume = 0.0;
  Vec3 moment;
  VolumeAndCentroid(*piece, &volume, &moment);
  if (volume < 0.0) {  // faces point inwards: flip them
    for (auto& t : piece->triangles) std::swap(t[1], t[2]);
    volume = -volume;
    moment = -moment;
  }
  if (!IsConvex(*piece, tolerance)) {
    ConvexPiece hull_piece;
    hull_piece.vertices = piece->vertices;
    hull_piece.triangles = hull;
    double hull_volume = 0.0;
    VolumeAndCentroid(hull_piece, &hull_volume, &moment);
    part->warnings.push_back(
        label +
        " is not convex: MuJoCo collides its convex hull, so the hull is used for "
        "collision, sensing, mass and outline (mesh volume " +
        FormatDouble(volume * 1e6) + " cm^3, hull " + FormatDouble(hull_volume * 1e6) + " cm^3)" +
        (single ? "; split the part into convex meshes (one per object) for its true shape"
                : "; split this mesh into convex meshes"));
    *piece = std::move(hull_piece);
    volume = hull_volume;
  }
  DropUnusedVertices(piece);
  core::ThrowUnless(volume > 1e-12 * extent * extent * extent + 0.0,
                    label + ": the piece has zero volume");
  DetectBox(piece, tolerance);
  *total_volume += volume;
  *total_moment += moment;
}

// A piece repeated (the same vertices again) counts its volume and mass twice, and the
// union of its outline with itself left the top-view outline empty (boost::geometry on
// coincident polygons; found by mesh_fuzz).
void CheckNoRepeatedPieces(const Workpiece& part, const std::vector<std::string>& names,
                           const std::string& path) {
  std::map<std::vector<std::array<double, 3>>, size_t> seen;
  for (size_t k = 0; k < part.pieces.size(); ++k) {
    std::vector<std::array<double, 3>> key;
    for (const Vec3& v : part.pieces[k].vertices) key.push_back({v.x(), v.y(), v.z()});
    std::sort(key.begin(), key.end());
    const auto [it, first] = seen.emplace(std::move(key), k);
    core::ThrowUnless(first, path + ": mesh '" + names[k] + "' (piece " + std::to_string(k) +
                                 ") repeats mesh '" + names[it->second] + "' (piece " +
                                 std::to_string(it->second) +
                                 "): the same vertices twice; each piece may appear once");
  }
}

// Bounding box, and bounding radius about the centroid.
void ComputeBounds(Workpiece* part) {
  part->aabb_min = part->aabb_max = part->pieces[0].vertices[0];
  for (const ConvexPiece& piece : part->pieces) {
    for (const Vec3& v : piece.vertices) {
      part->aabb_min = part->aabb_min.cwiseMin(v);
      part->aabb_max = part->aabb_max.cwiseMax(v);
      part->bounding_radius = std::max(part->bounding_radius, (v - part->centroid).norm());
    }
  }
}

}  // namespace

Workpiece LoadWorkpiece(const std::string& path, double unit_scale, const std::string& name) {
  // Import the file; its triangle meshes are the pieces.
  Assimp::Importer importer;
  const aiScene& scene = ImportMesh(path, unit_scale, importer);
  Workpiece part;
  part.name = name.empty() ? fs::path(path).stem().string() : name;
  part.source_file = path;
  const std::vector<std::string> names = CollectTrianglePieces(scene, path, unit_scale, &part);
  // Check and prepare each piece; sum volumes and moments.
  double total_volume = 0.0;
  Vec3 total_moment = Vec3::Zero();
  const bool single = part.pieces.size() == 1;
  for (size_t k = 0; k < part.pieces.size(); ++k) {
    const std::string label = path + ": mesh '" + names[k] + "' (piece " + std::to_string(k) + ")";
    PreparePiece(&part.pieces[k], label, single, &part, &total_volume, &total_moment);
  }
  CheckNoRepeatedPieces(part, names, path);
  // Mass properties and bounds.
  part.volume = total_volume;
  part.centroid = total_moment / total_volume;
  ComputeBounds(&part);
  // Parts for a bin are well under 10 m across (the silhouette reader's bound too). Larger
  // ones are a unit mistake (millimetres read as metres), and kilometre-long slivers left
  // the top-view outline empty (boost::geometry's union; found by mesh_fuzz).
  const double across = (part.aabb_max - part.aabb_min).maxCoeff();
  core::ThrowUnless(across <= kMaxPartSize,
                    path + ": the part is " + FormatDouble(across) + " m across (at most " +
                        FormatDouble(kMaxPartSize) + " m); check its unit scale (" +
                        FormatDouble(unit_scale) + " m per mesh unit; 0.001 for millimetres)");
  return part;
}

std::string FindDataDir(const std::string& sub) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("BINPICK_SOURCE_DIR"); env != nullptr && *env != '\0') {
    candidates.push_back(fs::path(env) / sub);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / sub);
    candidates.push_back(exe.parent_path() / ".." / ".." / sub);
    candidates.push_back(exe.parent_path() / ".." / "share" / "binpick" / sub);
  }
#ifdef BINPICK_SOURCE_DIR
  candidates.push_back(fs::path(BINPICK_SOURCE_DIR) / sub);
#endif
  candidates.push_back(fs::current_path(ec) / sub);
  for (const fs::path& c : candidates) {
    if (fs::is_directory(c, ec)) return fs::weakly_canonical(c, ec).string();
  }
  return "";
}

std::string ModelsDir() {
  if (const char* env = std::getenv("BINPICK_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string dir = FindDataDir("models");
  core::ThrowUnless(
      !dir.empty(),
      "cannot find the models/ folder: set BINPICK_SOURCE_DIR to the binpick source tree");
  return dir;
}

std::vector<std::string> BuiltinModelNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(ModelsDir(), ec)) {
    if (entry.path().extension() == ".obj") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string BuiltinModelPath(const std::string& name) {
  const std::vector<std::string> names = BuiltinModelNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw core::InputError("unknown model '" + name + "' (built-in models: " + list + ")");
  }
  return (fs::path(ModelsDir()) / (name + ".obj")).string();
}

double TopZ(const Workpiece& part, const Vec3& p_WP, const Eigen::Quaterniond& q_WP) {
  const Eigen::Matrix3d R = q_WP.normalized().toRotationMatrix();
  double top = -std::numeric_limits<double>::infinity();
  for (const ConvexPiece& piece : part.pieces) {
    for (const Vec3& v : piece.vertices) top = std::max(top, (R * v + p_WP).z());
  }
  return top;
}

}  // namespace binpick::sim
