#include "sim/scene/workpiece.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/errors.h"
#include "sim/scene/mujoco_handles.h"

namespace binpick::sim {
namespace {

using core::Vec3;

std::string WriteTemp(const std::string& name, const std::string& content) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string Fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.10g", x);
  return b;
}

double ContourArea(const core::Contour& c) {
  double a = 0.0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    a += core::Cross(c.points[i], c.points[(i + 1) % c.points.size()]);
  }
  return 0.5 * a;
}

TEST(WorkpieceTest, LibraryHasThirteenPartsOfFiveToTwentyCentimetres) {
  const std::vector<std::string> names = BuiltinModelNames();
  EXPECT_GE(names.size(), 13u);
  for (const char* required :
       {"l_bracket", "t_bar", "u_channel", "flange", "hex_nut", "connecting_rod", "gear_blank",
        "angle_plate", "dowel_pin", "clevis_pin", "cross_bracket", "washer", "bent_bracket"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Workpiece wp = LoadWorkpiece(BuiltinModelPath(name), 1.0, name);
    EXPECT_TRUE(wp.warnings.empty()) << wp.warnings.front();  // every piece is convex
    const double size = (wp.aabb_max - wp.aabb_min).maxCoeff();
    EXPECT_GE(size, 0.05);
    EXPECT_LE(size, 0.20 + 1e-9);
    EXPECT_GT(wp.volume, 0.0);
  }
}

TEST(WorkpieceTest, VolumeOfKnownShapes) {
  // L-bracket: 120 x 60 x 8 mm base + 8 x 60 x 72 mm leg.
  const Workpiece l = LoadWorkpiece(BuiltinModelPath("l_bracket"));
  EXPECT_NEAR(l.volume, 0.12 * 0.06 * 0.008 + 0.008 * 0.06 * 0.072, 1e-9);
  ASSERT_EQ(l.pieces.size(), 2u);
  EXPECT_TRUE(l.pieces[0].is_box);
  EXPECT_TRUE(l.pieces[1].is_box);
  // Flange: a 24-gon of radius 60 mm minus a 12-gon of radius 20 mm, 12 mm thick.
  const Workpiece f = LoadWorkpiece(BuiltinModelPath("flange"));
  const double outer = 0.5 * 24 * 0.06 * 0.06 * std::sin(2 * M_PI / 24);
  const double inner = 0.5 * 12 * 0.02 * 0.02 * std::sin(2 * M_PI / 12);
  EXPECT_NEAR(f.volume, (outer - inner) * 0.012, 1e-8);
  EXPECT_FALSE(f.pieces[0].is_box);
}

TEST(WorkpieceTest, VolumeOfTheCrossWasherAndBentBracket) {
  // Cross bracket: a 150 x 40 mm bar and two 55 x 40 mm arms, 10 mm plate, all boxes.
  const Workpiece cross = LoadWorkpiece(BuiltinModelPath("cross_bracket"));
  EXPECT_NEAR(cross.volume, (0.15 * 0.04 + 2 * 0.055 * 0.04) * 0.01, 1e-9);
  ASSERT_EQ(cross.pieces.size(), 3u);
  for (const ConvexPiece& p : cross.pieces) EXPECT_TRUE(p.is_box);
  // Washer: a 24-gon of radius 35 mm minus a 12-gon of radius 15 mm, 10 mm thick.
  const Workpiece w = LoadWorkpiece(BuiltinModelPath("washer"));
  const double outer = 0.5 * 24 * 0.035 * 0.035 * std::sin(2 * M_PI / 24);
  const double inner = 0.5 * 12 * 0.015 * 0.015 * std::sin(2 * M_PI / 12);
  EXPECT_NEAR(w.volume, (outer - inner) * 0.01, 1e-8);
  // Bent bracket: mitred at the bend, so the sheet is exactly thickness x centreline
  // length (100 + 80 mm) x width. The OBJ's 1 um rounding moves it by 2.4e-9 m^3; two
  // plain rectangles butted at the bend would leave a wedge of about 4e-7 m^3 open or doubled.
  const Workpiece b = LoadWorkpiece(BuiltinModelPath("bent_bracket"));
  ASSERT_EQ(b.pieces.size(), 2u);
  EXPECT_NEAR(b.volume, 0.006 * 0.18 * 0.06, 1e-8);
  // The leg rises 80 mm x sin 45 degrees above the 6 mm base sheet's mid-plane.
  EXPECT_NEAR(b.aabb_max.z(), 0.003 + 0.08 * std::sin(M_PI / 4) + 0.003 * std::cos(M_PI / 4), 2e-6);
}

TEST(WorkpieceTest, MujocoMassFollowsDensity) {
  InstallMujocoHandlers();
  for (const std::string& name : BuiltinModelNames()) {
    SCOPED_TRACE(name);
    const Workpiece wp = LoadWorkpiece(BuiltinModelPath(name), 1.0, name);
    // One body of mesh geoms compiled by MuJoCo with density 7850 (exactmeshinertia, as
    // the scene does: 2.2.2's default is off by up to 6% for these shapes).
    std::string assets, geoms;
    std::vector<VirtualFile> files;
    for (size_t k = 0; k < wp.pieces.size(); ++k) {
      const ConvexPiece& p = wp.pieces[k];
      std::string verts;
      for (const Vec3& v : p.vertices)
        verts += Fmt(v.x()) + " " + Fmt(v.y()) + " " + Fmt(v.z()) + " ";
      assets += "<mesh name=\"m" + std::to_string(k) + "\" vertex=\"" + verts + "\"/>";
      geoms += "<geom type=\"mesh\" mesh=\"m" + std::to_string(k) + "\" density=\"7850\"/>";
    }
    ModelPtr model = CompileMjcf("<mujoco><compiler exactmeshinertia=\"true\"/><asset>" + assets +
                                 "</asset><worldbody><body><freejoint/>" + geoms +
                                 "</body></worldbody></mujoco>");
    EXPECT_NEAR(model->body_mass[1], 7850.0 * wp.volume, 1e-3 * 7850.0 * wp.volume);
  }
}

TEST(WorkpieceTest, SingleNonConvexMeshWarnsThatItsHullIsUsed) {
  // An L-shaped prism as one mesh (non-convex), written as OBJ.
  const std::string obj = R"(o lshape
v 0 0 0
v 2 0 0
v 2 1 0
v 1 1 0
v 1 2 0
v 0 2 0
v 0 0 1
v 2 0 1
v 2 1 1
v 1 1 1
v 1 2 1
v 0 2 1
f 1 4 2
f 2 4 3
f 1 6 4
f 4 6 5
f 7 8 10
f 8 9 10
f 7 10 12
f 10 11 12
f 1 2 8
f 1 8 7
f 2 3 9
f 2 9 8
f 3 4 10
f 3 10 9
f 4 5 11
f 4 11 10
f 5 6 12
f 5 12 11
f 6 1 7
f 6 7 12
)";
  const Workpiece wp = LoadWorkpiece(WriteTemp("lshape.obj", obj), 0.05);
  ASSERT_EQ(wp.warnings.size(), 1u);
  EXPECT_NE(wp.warnings[0].find("not convex"), std::string::npos) << wp.warnings[0];
  EXPECT_NE(wp.warnings[0].find("hull"), std::string::npos);
  EXPECT_NE(wp.warnings[0].find("lshape.obj"), std::string::npos);
  // The hull of the L (0.05 scale): 3.5 of 4 unit squares, times the thickness.
  EXPECT_NEAR(wp.volume, 3.5 * std::pow(0.05, 3), 1e-9);
}

TEST(WorkpieceTest, UnitScaleAppliesAndAsciiStlLoads) {
  const std::string stl = R"(solid tetra
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 100 0
vertex 100 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 100 0 0
vertex 0 0 100
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 100
vertex 0 100 0
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 100 0 0
vertex 0 100 0
vertex 0 0 100
endloop
endfacet
endsolid tetra
)";
  const Workpiece wp = LoadWorkpiece(WriteTemp("tetra_mm.stl", stl), 0.001);
  EXPECT_TRUE(wp.warnings.empty());
  EXPECT_NEAR(wp.volume, 0.1 * 0.1 * 0.1 / 6.0, 1e-12);
  EXPECT_NEAR(wp.aabb_max.x(), 0.1, 1e-12);
}

TEST(WorkpieceTest, MissingBrokenAndEmptyFilesNameTheFile) {
  for (const std::string& path :
       {std::string("/no/such/dir/part.stl"),
        WriteTemp("garbage.stl", "this is not a mesh at all\x01\x02"),
        WriteTemp("empty.obj", "# nothing here\n"),
        WriteTemp("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n")}) {
    SCOPED_TRACE(path);
    try {
      LoadWorkpiece(path);
      ADD_FAILURE() << "expected InputError";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(LoadWorkpiece(BuiltinModelPath("flange"), -1.0), core::InputError);
  EXPECT_THROW(LoadWorkpiece(BuiltinModelPath("flange"), std::nan("")), core::InputError);
  EXPECT_THROW(
      LoadWorkpiece(WriteTemp(
          "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 nan\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n")),
      core::InputError);
  EXPECT_THROW(BuiltinModelPath("sprocket"), core::InputError);
}

TEST(WorkpieceTest, OpenAndInconsistentSurfacesAreRejectedNamingTheEdge) {
  // A unit cube: 8 corners, 12 triangles facing out.
  const std::string corners =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
  const std::string sides =
      "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"
      "f 5 6 7\nf 5 7 8\n";
  const std::string bottom = "f 1 3 2\nf 1 4 3\n";
  const Workpiece cube = LoadWorkpiece(WriteTemp("cube.obj", corners + sides + bottom));
  EXPECT_NEAR(cube.volume, 1.0, 1e-12);
  EXPECT_TRUE(cube.warnings.empty());

  struct Case {
    std::string name, obj, message;
  };
  const Case cases[] = {
      // No bottom: every vertex is on the hull, so the convexity test alone passes it,
      // but its "volume" would depend on where the origin is.
      {"open_box.obj", corners + sides, "has a triangle on one side only"},
      // One bottom triangle flipped.
      {"flipped.obj", corners + sides + "f 1 2 3\nf 1 4 3\n", "same direction"},
      // The bottom twice: four triangles on its edges.
      {"fin.obj", corners + sides + bottom + bottom, "same direction"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteTemp(c.name, c.obj);
    try {
      LoadWorkpiece(path);
      ADD_FAILURE() << "expected InputError";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find("not a closed surface"), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_NE(what.find("edge ("), std::string::npos) << what;  // the value: which edge
    }
  }
}

TEST(WorkpieceTest, FlangeLyingFlatShowsItsHoleFromAbove) {
  const Workpiece f = LoadWorkpiece(BuiltinModelPath("flange"));
  const core::Silhouette flat =
      TopViewOutline(f, Vec3(0.1, 0.2, 0.0), Eigen::Quaterniond::Identity());
  ASSERT_EQ(flat.contours.size(), 2u);
  const double outer = ContourArea(flat.contours[0]), hole = ContourArea(flat.contours[1]);
  EXPECT_GT(outer, 0.0);  // counter-clockwise
  EXPECT_LT(hole, 0.0);   // clockwise
  // OBJ coordinates carry 6 decimals: areas agree to about 1e-7 m^2.
  EXPECT_NEAR(outer, 0.5 * 24 * 0.0036 * std::sin(2 * M_PI / 24), 2e-7);
  EXPECT_NEAR(-hole, 0.5 * 12 * 0.0004 * std::sin(2 * M_PI / 12), 1e-7);
  // On its edge, no hole can be seen through: one contour, 120 x 12 mm.
  const Eigen::Quaterniond edge(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  const core::Silhouette side = TopViewOutline(f, Vec3::Zero(), edge);
  ASSERT_EQ(side.contours.size(), 1u);
  EXPECT_NEAR(ContourArea(side.contours[0]), 0.12 * 0.012, 2e-5);
  EXPECT_NEAR(TopZ(f, Vec3(0, 0, 0.5), Eigen::Quaterniond::Identity()), 0.512, 1e-9);
}

TEST(WorkpieceTest, LBracketOutlineIsTheUnionOfItsPieces) {
  const Workpiece l = LoadWorkpiece(BuiltinModelPath("l_bracket"));
  // Standing on its leg's end: seen from above, the L profile 120 x 80 minus the notch.
  const Eigen::Quaterniond stand(Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()));
  const core::Silhouette s = TopViewOutline(l, Vec3::Zero(), stand);
  ASSERT_EQ(s.contours.size(), 1u);
  EXPECT_NEAR(ContourArea(s.contours[0]), 0.12 * 0.008 + 0.008 * 0.072, 1e-9);
  EXPECT_EQ(s.contours[0].points.size(), 6u);
}

TEST(WorkpieceTest, ConvexHullOfACube) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior
  const auto hull = ConvexHull3(pts);
  EXPECT_EQ(hull.size(), 12u);
  for (const auto& t : hull) {
    for (int i : t) EXPECT_NE(i, 8);
  }
  EXPECT_TRUE(ConvexHull3({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}).empty());
}

}  // namespace
}  // namespace binpick::sim
