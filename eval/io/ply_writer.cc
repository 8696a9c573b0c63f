#include "eval/io/ply_writer.h"

#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "core/errors.h"
#include "eval/io/output_file.h"

namespace binpick::eval {
namespace {

// Appends the IEEE-754 bytes of `value` in little-endian order, whatever the host order.
void AppendFloatLe(std::string& out, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

}  // namespace

std::string PlyToString(const std::vector<PlyPoint>& points, PlyFormat format,
                        const std::vector<std::string>& comments) {
  std::ostringstream header;
  header << "ply\n"
         << "format " << (format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
         << " 1.0\n";
  for (const std::string& comment : comments) {
    core::ThrowUnless(comment.find_first_of("\r\n") == std::string::npos,
                      "PLY comment contains a line break: '" + comment + "'");
    header << "comment " << comment << "\n";
  }
  header << "element vertex " << points.size() << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "property uchar cameras\nproperty float depth_spread\n"
         << "end_header\n";
  std::string out = header.str();
  if (format == PlyFormat::kAscii) {
    std::ostringstream body;
    body << std::setprecision(9);
    for (const PlyPoint& p : points) {
      body << static_cast<float>(p.p_W.x()) << ' ' << static_cast<float>(p.p_W.y()) << ' '
           << static_cast<float>(p.p_W.z()) << ' ' << static_cast<int>(p.cameras) << ' '
           << static_cast<float>(p.depth_spread) << '\n';
    }
    out += body.str();
  } else {
    out.reserve(out.size() + points.size() * 17);
    for (const PlyPoint& p : points) {
      AppendFloatLe(out, static_cast<float>(p.p_W.x()));
      AppendFloatLe(out, static_cast<float>(p.p_W.y()));
      AppendFloatLe(out, static_cast<float>(p.p_W.z()));
      out.push_back(static_cast<char>(p.cameras));
      AppendFloatLe(out, static_cast<float>(p.depth_spread));
    }
  }
  return out;
}

void WritePlyFile(const std::string& path, const std::vector<PlyPoint>& points, PlyFormat format,
                  const std::vector<std::string>& comments) {
  WriteFileAtomically(path, PlyToString(points, format, comments));
}

PlyFormat ParsePlyFormat(const std::string& name) {
  if (name == "binary") return PlyFormat::kBinaryLittleEndian;
  if (name == "ascii") return PlyFormat::kAscii;
  throw core::InputError("PLY format: expected \"binary\" or \"ascii\", got \"" + name + "\"");
}

}  // namespace binpick::eval
