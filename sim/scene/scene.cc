#include "sim/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "core/checks.h"
#include "core/errors.h"

namespace binpick::sim {
namespace {

using core::Vec3;

// 17 significant digits: the MJCF text is pinned by recorded scenes.
std::string Num(double x) { return core::FormatNumber(x, 17); }

std::string Vec(const Vec3& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

// Binary STL of a piece (float32, as MuJoCo stores mesh vertices anyway).
std::string BinaryStl(const ConvexPiece& piece) {
  std::string out(80, '\0');
  const std::string header = "binpick convex piece";
  std::memcpy(out.data(), header.data(), header.size());
  auto put_u32 = [&](std::uint32_t x) {
    char b[4];
    std::memcpy(b, &x, 4);
    out.append(b, 4);
  };
  auto put_f32 = [&](double x) {
    const float f = static_cast<float>(x);
    char b[4];
    std::memcpy(b, &f, 4);
    out.append(b, 4);
  };
  put_u32(static_cast<std::uint32_t>(piece.triangles.size()));
  for (const auto& t : piece.triangles) {
    const Vec3& a = piece.vertices[t[0]];
    const Vec3& b = piece.vertices[t[1]];
    const Vec3& c = piece.vertices[t[2]];
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    for (int i = 0; i < 3; ++i) put_f32(n[i]);
    for (const Vec3* v : {&a, &b, &c}) {
      for (int i = 0; i < 3; ++i) put_f32((*v)[i]);
    }
    out.append(2, '\0');
  }
  return out;
}

std::string MeshName(int workpiece, int piece) {
  return "w" + std::to_string(workpiece) + "_p" + std::to_string(piece);
}

// Rows of the constraint Jacobian one contact adds.
// Rows of the constraint Jacobian one contact adds, in the phase (settling or pick) that
// needs more; the pads' condim 4 is assumed for the pick.
int RowsPerContact(const PhysicsDef& p) {
  const auto rows = [](const std::string& cone, int condim) {
    if (condim == 1) return 1;
    return cone == "elliptic" ? condim : 2 * (condim - 1);
  };
  return std::max(rows(p.cone, p.condim), rows(p.pick.cone, std::max(p.condim, 4)));
}

struct BufferSizes {
  int nconmax, njmax, nstack;
};

// Buffers sized from the part geoms G: piles of the paper scenario peaked at about 2.3
// contacts per geom (310 contacts, 1240 rows for G = 138; README figures), so 6 G contacts
// and 3/4 of their rows leave a margin above 2x. MuJoCo 2.2.2 allocates njmax^2 numbers
// for the dual solver's matrix in every mjData, so njmax is not made huge.
BufferSizes SizeBuffers(const Scenario& sc, int part_geoms, int extra_bodies) {
  BufferSizes b{};
  const int rows = RowsPerContact(sc.physics);
  const int geoms = part_geoms + 8 * extra_bodies;
  b.nconmax = sc.physics.nconmax > 0 ? sc.physics.nconmax : std::max(200, 6 * geoms);
  b.njmax = sc.physics.njmax > 0 ? sc.physics.njmax : std::max(500, b.nconmax * rows * 3 / 4);
  b.nstack = sc.physics.nstack > 0 ? sc.physics.nstack : std::max(1000000, 60 * b.njmax);
  return b;
}

struct PartPose {
  Vec3 p = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

std::string BuildMjcf(const Scenario& sc, const std::vector<Workpiece>& workpieces,
                      const std::vector<int>& part_workpiece, const std::vector<PartPose>& poses,
                      const SceneExtras& extras, const std::string& mesh_dir) {
  int part_geoms = 0;
  for (int w : part_workpiece) part_geoms += static_cast<int>(workpieces[w].pieces.size());
  const BufferSizes buffers = SizeBuffers(sc, part_geoms, extras.extra_bodies);
  const PhysicsDef& ph = sc.physics;
  std::ostringstream x;
  x << "<mujoco model=\"binpick\">\n";
  // exactmeshinertia: 2.2.2's default mesh inertia is off by up to 6% for these parts.
  x << "  <compiler angle=\"radian\" autolimits=\"true\" exactmeshinertia=\"true\""
    << (mesh_dir.empty() ? "" : " meshdir=\"" + mesh_dir + "\"") << "/>\n";
  x << "  <option timestep=\"" << Num(ph.timestep) << "\" integrator=\"" << ph.integrator
    << "\" solver=\"" << ph.solver << "\" iterations=\"" << ph.iterations << "\" tolerance=\""
    << Num(ph.tolerance) << "\" cone=\"" << ph.cone << "\" impratio=\"" << Num(ph.impratio)
    << "\" noslip_iterations=\"" << ph.noslip_iterations << "\"/>\n";
  x << "  <size nconmax=\"" << buffers.nconmax << "\" njmax=\"" << buffers.njmax << "\" nstack=\""
    << buffers.nstack << "\"/>\n";
  x << "  <visual><global offwidth=\"1280\" offheight=\"960\"/><map znear=\"0.01\" "
       "zfar=\"50\"/></visual>\n";
  x << "  <default><geom condim=\"" << ph.condim << "\"/></default>\n";
  x << "  <asset>\n";
  x << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\".25 .27 .3\" rgb2=\".3 "
       ".32 .35\" "
       "width=\"256\" height=\"256\"/>\n";
  x << "    <material name=\"floor\" texture=\"grid\" texrepeat=\"8 8\"/>\n";
  x << "    <material name=\"bin\" rgba=\".35 .45 .6 .5\"/>\n";
  x << "    <material name=\"steel\" rgba=\".72 .74 .78 1\" specular=\".6\" shininess=\".5\"/>\n";
  for (size_t w = 0; w < workpieces.size(); ++w) {
    for (size_t k = 0; k < workpieces[w].pieces.size(); ++k) {
      if (workpieces[w].pieces[k].is_box) continue;
      const std::string name = MeshName(static_cast<int>(w), static_cast<int>(k));
      x << "    <mesh name=\"" << name << "\" file=\"" << name << ".stl\"/>\n";
    }
  }
  x << extras.asset << "  </asset>\n";
  x << "  <worldbody>\n";
  x << "    <light pos=\"0 0 6\" dir=\"0 0 -1\" directional=\"true\" diffuse=\".8 .8 .8\"/>\n";
  const double hx = 0.5 * sc.bin.inner_size[0], hy = 0.5 * sc.bin.inner_size[1];
  const double t = sc.bin.wall_thickness, h = sc.bin.height;
  const std::string bin_attrs = " group=\"" + std::to_string(kBinGeomGroup) + "\" friction=\"" +
                                Num(sc.bin.friction) + " 0.005 0.0001\"";
  x << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" material=\"floor\"" << bin_attrs
    << "/>\n";
  auto wall = [&](const char* name, const Vec3& pos, const Vec3& half) {
    x << "    <geom name=\"" << name << "\" type=\"box\" pos=\"" << Vec(pos) << "\" size=\""
      << Vec(half) << "\" material=\"bin\"" << bin_attrs << "/>\n";
  };
  wall("bin_wall_xneg", Vec3(-hx - 0.5 * t, 0, 0.5 * h), Vec3(0.5 * t, hy + t, 0.5 * h));
  wall("bin_wall_xpos", Vec3(hx + 0.5 * t, 0, 0.5 * h), Vec3(0.5 * t, hy + t, 0.5 * h));
  wall("bin_wall_yneg", Vec3(0, -hy - 0.5 * t, 0.5 * h), Vec3(hx, 0.5 * t, 0.5 * h));
  wall("bin_wall_ypos", Vec3(0, hy + 0.5 * t, 0.5 * h), Vec3(hx, 0.5 * t, 0.5 * h));
  for (size_t i = 0; i < part_workpiece.size(); ++i) {
    const int w = part_workpiece[i];
    const Workpiece& wp = workpieces[w];
    const WorkpieceDef& def = sc.workpieces[w];
    const std::string body = "part" + std::to_string(i);
    x << "    <body name=\"" << body << "\" pos=\"" << Vec(poses[i].p) << "\" quat=\""
      << Quat(poses[i].q) << "\">\n";
    x << "      <freejoint name=\"" << body << "_joint\"/>\n";
    for (size_t k = 0; k < wp.pieces.size(); ++k) {
      const ConvexPiece& piece = wp.pieces[k];
      x << "      <geom name=\"" << body << "_g" << k << "\"";
      if (piece.is_box) {
        x << " type=\"box\" pos=\"" << Vec(piece.box_center) << "\" quat=\""
          << Quat(piece.box_orientation) << "\" size=\"" << Vec(piece.box_half_size) << "\"";
      } else {
        x << " type=\"mesh\" mesh=\"" << MeshName(w, static_cast<int>(k)) << "\"";
      }
      x << " density=\"" << Num(def.density) << "\" friction=\"" << Num(def.friction)
        << " 0.005 0.0001\" group=\"" << kPartGeomGroup << "\" material=\"steel\"/>\n";
    }
    x << "    </body>\n";
  }
  x << extras.worldbody << "  </worldbody>\n";
  if (!extras.contact.empty()) x << "  <contact>\n" << extras.contact << "  </contact>\n";
  if (!extras.equality.empty()) x << "  <equality>\n" << extras.equality << "  </equality>\n";
  if (!extras.actuator.empty()) x << "  <actuator>\n" << extras.actuator << "  </actuator>\n";
  if (!extras.sensor.empty()) x << "  <sensor>\n" << extras.sensor << "  </sensor>\n";
  x << "</mujoco>\n";
  return x.str();
}

std::vector<VirtualFile> MeshFiles(const std::vector<Workpiece>& workpieces) {
  std::vector<VirtualFile> files;
  for (size_t w = 0; w < workpieces.size(); ++w) {
    for (size_t k = 0; k < workpieces[w].pieces.size(); ++k) {
      if (workpieces[w].pieces[k].is_box) continue;
      files.push_back({MeshName(static_cast<int>(w), static_cast<int>(k)) + ".stl",
                       BinaryStl(workpieces[w].pieces[k])});
    }
  }
  return files;
}

}  // namespace

Scene Scene::Build(const Scenario& scenario, const SceneExtras& extras) {
  Scene scene;
  scene.scenario_ = scenario;
  // Load each workpiece once; a part is one copy of one workpiece.
  for (const WorkpieceDef& def : scenario.workpieces) {
    Workpiece wp = def.model.empty()
                       ? LoadWorkpiece(def.mesh, def.unit_scale)
                       : LoadWorkpiece(BuiltinModelPath(def.model), def.unit_scale, def.model);
    for (const std::string& w : wp.warnings) scene.warnings_.push_back(w);
    scene.workpieces_.push_back(std::move(wp));
  }
  std::vector<int> part_workpiece;
  for (size_t w = 0; w < scenario.workpieces.size(); ++w) {
    for (int c = 0; c < scenario.workpieces[w].count; ++c)
      part_workpiece.push_back(static_cast<int>(w));
  }
  // Initial poses (qpos0): a column above the bin, never overlapping; piles set their own.
  std::vector<PartPose> poses(part_workpiece.size());
  double z = scenario.bin.height + 0.5;
  for (size_t i = 0; i < poses.size(); ++i) {
    const Workpiece& wp = scene.workpieces_[part_workpiece[i]];
    z += wp.bounding_radius;
    poses[i].p = Vec3(0, 0, z) - wp.centroid;
    z += wp.bounding_radius + 0.01;
  }
  scene.mjcf_ = BuildMjcf(scenario, scene.workpieces_, part_workpiece, poses, extras, "");
  scene.extras_ = extras;
  scene.part_workpiece_ = part_workpiece;
  scene.mesh_files_ = MeshFiles(scene.workpieces_);
  try {
    scene.model_ = CompileMjcf(scene.mjcf_, scene.mesh_files_);
  } catch (const MujocoError& e) {
    std::string names;
    for (const WorkpieceDef& def : scenario.workpieces) {
      names += (names.empty() ? "" : ", ") + (def.model.empty() ? def.mesh : def.model);
    }
    throw MujocoError(std::string(e.what()) + " (workpieces: " + names + ")");
  }
  const mjModel& m = *scene.model_;
  for (size_t i = 0; i < part_workpiece.size(); ++i) {
    ScenePart part;
    part.workpiece = part_workpiece[i];
    const std::string body = "part" + std::to_string(i);
    part.body_id = mj_name2id(&m, mjOBJ_BODY, body.c_str());
    assert(part.body_id >= 0);
    const int joint = m.body_jntadr[part.body_id];
    part.qpos_adr = m.jnt_qposadr[joint];
    part.dof_adr = m.jnt_dofadr[joint];
    part.first_geom = m.body_geomadr[part.body_id];
    part.geom_count = m.body_geomnum[part.body_id];
    scene.parts_.push_back(part);
  }
  return scene;
}

DataPtr Scene::MakeData() const {
  DataPtr data = sim::MakeData(*model_);
  mj_forward(model_.get(), data.get());
  return data;
}

void Scene::ResetData(mjData* data) const {
  mj_resetData(model_.get(), data);
  mj_forward(model_.get(), data);
}

Vec3 Scene::PartPosition(const mjData& data, int part) const {
  const mjtNum* p = data.xpos + 3 * parts_[part].body_id;
  return Vec3(p[0], p[1], p[2]);
}

Eigen::Quaterniond Scene::PartOrientation(const mjData& data, int part) const {
  const mjtNum* q = data.xquat + 4 * parts_[part].body_id;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

MjcfExport ExportMjcf(const Scene& scene, const mjData& data, const std::string& mesh_dir) {
  std::vector<PartPose> poses(scene.parts().size());
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].p = scene.PartPosition(data, static_cast<int>(i));
    poses[i].q = scene.PartOrientation(data, static_cast<int>(i));
  }
  MjcfExport out;
  out.xml = BuildMjcf(scene.scenario(), scene.workpieces(), scene.part_workpiece_, poses,
                      scene.extras_, mesh_dir);
  for (const VirtualFile& f : scene.mesh_files()) {
    out.files.push_back({mesh_dir.empty() ? f.name : mesh_dir + "/" + f.name, f.content});
  }
  return out;
}

}  // namespace binpick::sim
