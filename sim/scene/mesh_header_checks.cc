// Mesh file headers refused before assimp reads them: each check stands for a file that
// made assimp 5.2.5 hang, abort, corrupt its heap or run out of memory (found by
// fuzz/mesh_fuzz.cc).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include "core/checks.h"
#include "core/errors.h"
#include "sim/scene/workpiece_steps.h"

namespace binpick::sim::workpiece_internal {

namespace fs = std::filesystem;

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

}  // namespace binpick::sim::workpiece_internal
