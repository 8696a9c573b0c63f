#include "eval/report/replay_html.h"

#include <cctype>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/report/report.h"
#include "eval/report/snapshots_layout.h"

namespace binpick::eval {
namespace {

using json = nlohmann::ordered_json;

// Base64 of the bytes of a numeric array (x86 and ARM are little-endian, as the
// browser's typed arrays read them).
template <typename T>
std::string Packed(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return Base64(bytes);
}

json TrackJson(const sim::ReplayTrack& track) {
  json j;
  j["frames"] = track.frames();
  j["times"] = Packed(track.times);
  j["poses"] = Packed(track.poses);
  j["phases"] = json::array();
  for (const auto& [name, frame] : track.phases) j["phases"].push_back({name, frame});
  return j;
}

json SceneJson(const sim::ReplayScene& scene) {
  json j;
  j["bodies"] = scene.bodies;
  j["geoms"] = json::array();
  for (const sim::ReplayGeom& g : scene.geoms) {
    j["geoms"].push_back({{"body", g.body},
                          {"type", g.type},
                          {"mesh", g.mesh},
                          {"group", g.group},
                          {"size", g.size},
                          {"pos", g.pos},
                          {"quat", g.quat},
                          {"rgba", g.rgba}});
  }
  j["meshes"] = json::array();
  for (const sim::ReplayMesh& m : scene.meshes) {
    j["meshes"].push_back({{"vertices", Packed(m.vertices)}, {"faces", Packed(m.faces)}});
  }
  return j;
}

json PartJson(const sim::ReplayPart& p) {
  json j;
  j["k"] = p.k;
  j["points"] = Packed(p.points);
  j["kinds"] = Packed(p.kinds);
  j["misses"] = p.misses;
  j["sensor_time_s"] = p.sensor_time;
  j["top_z"] = p.top_z;
  j["silhouette"] = json::array();
  for (const core::Contour& c : p.silhouette.contours) {
    json pts = json::array();
    for (const core::Vec2& q : c.points) pts.push_back({q.x(), q.y()});
    j["silhouette"].push_back({{"closed", c.closed}, {"points", pts}});
  }
  return j;
}

json GraspJson(const core::Grasp& g, int part) {
  json contacts = json::array();
  for (const core::Segment2& s : g.contacts) {
    contacts.push_back({s.a.x(), s.a.y(), s.b.x(), s.b.y()});
  }
  return {{"part", part},      {"center", {g.center.x(), g.center.y()}},
          {"theta", g.theta},  {"aperture", g.aperture},
          {"score", g.score},  {"contacts", contacts}};
}

// Slip of the executed pick: at the last checkpoint the part was in the hand.
json SlipJson(const sim::PickTrialResult& r) {
  if (!r.execution) return nullptr;
  const auto& e = *r.execution;
  const auto& at = e.after_transport ? e.after_transport : e.after_lift;
  if (!at) return nullptr;
  return {{"mm", at->slip_mm},
          {"deg", at->slip_deg},
          {"at", e.after_transport ? "transport" : "lift"}};
}

json PickJson(const sim::Replay& replay, const sim::PickTrialResult& r) {
  json j;
  j["criterion"] = r.criterion;
  j["outcome"] = sim::PickOutcomeName(r.outcome);
  j["detail"] = r.detail;
  j["slip"] = SlipJson(r);
  j["target_part"] = r.target_part;
  j["grasps"] = json::array();
  const auto ranked = replay.ranked.find(r.criterion);
  if (ranked != replay.ranked.end() && !ranked->second.empty()) {
    const auto& [part, grasps] = ranked->second.back();  // the part it picked last
    for (const core::Grasp& g : grasps) j["grasps"].push_back(GraspJson(g, part));
  }
  j["executed"] = r.grasp ? GraspJson(*r.grasp, -1) : json(nullptr);
  const auto track = replay.picks.find(r.criterion);
  j["track"] = TrackJson(track != replay.picks.end() ? track->second : sim::ReplayTrack());
  return j;
}

// JSON inside a <script>: "</" would end the element.
std::string ScriptSafe(std::string text) {
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string ReadScript(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::InputError("replay: " + path + ": not found (install Debian's libjs-three)");
  }
  return ScriptSafe(ReadFileOrThrow(path));
}

// Percent-encoding for a URL fragment value.
std::string UrlEncoded(const std::string& s) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

}  // namespace

std::string ReplayLink(const std::string& dir, std::int64_t index, const std::string& criterion) {
  const std::string rel = "snapshots/" + SnapshotTrialFolder(index) + "/" + kReplayFile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::path(dir) / rel, ec)) return "";
  return "<br><a class=\"replay\" href=\"" + rel + "#criterion=" + UrlEncoded(criterion) +
         "\">3D replay</a>";
}

json ReplayToJson(const sim::Replay& replay, const std::vector<sim::PickTrialResult>& results,
                  std::uint64_t seed, std::int64_t index) {
  json j;
  j["format"] = "binpick-replay/1";
  j["seed"] = seed;
  j["index"] = index;
  j["fps"] = replay.fps;
  j["pile_status"] = results.empty() ? "" : results.front().pile_status;
  j["scene"] = SceneJson(replay.scene);
  j["pile"] = TrackJson(replay.pile);
  j["parts"] = json::array();
  for (const sim::ReplayPart& p : replay.parts) j["parts"].push_back(PartJson(p));
  j["picks"] = json::array();
  for (const sim::PickTrialResult& r : results) j["picks"].push_back(PickJson(replay, r));
  return j;
}

std::string ReplayHtml(const json& data, const std::string& three_dir) {
  const std::string three = ReadScript(three_dir + "/three.min.js");
  const std::string orbit = ReadScript(three_dir + "/examples/js/controls/OrbitControls.js");
  return ReplayViewerPage(three, orbit, ScriptSafe(data.dump()));
}

std::size_t WriteReplayHtml(const std::string& path, const sim::Replay& replay,
                            const std::vector<sim::PickTrialResult>& results, std::uint64_t seed,
                            std::int64_t index) {
  const std::string html = ReplayHtml(ReplayToJson(replay, results, seed, index));
  WriteFileAtomically(path, html);
  return html.size();
}

}  // namespace binpick::eval
