#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/core/mesh.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/core/shape.hpp"

namespace gtamp {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kVendor = std::string(GTAMP_SOURCE_DIR) + "/robots/vendor/abb_irb1600_support/meshes/irb1600/";

/// A unit cube centred at the origin, 12 triangles, as ASCII STL.
std::string cube_stl(const std::string& vertex_text = "") {
  const double c[8][3] = {{-.5, -.5, -.5}, {.5, -.5, -.5}, {.5, .5, -.5}, {-.5, .5, -.5},
                          {-.5, -.5, .5},  {.5, -.5, .5},  {.5, .5, .5},  {-.5, .5, .5}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::ostringstream s;
  s << "solid cube\n";
  for (const auto& t : f) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int i : t) {
      if (!vertex_text.empty() && &t == &f[0] && i == 0)
        s << "   vertex " << vertex_text << "\n";
      else
        s << "   vertex " << c[i][0] << " " << c[i][1] << " " << c[i][2] << "\n";
    }
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid cube\n";
  return s.str();
}

double hull_volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.hull_triangles)
    v += m.hull_vertices[t[0]].dot(m.hull_vertices[t[1]].cross(m.hull_vertices[t[2]])) / 6.0;
  return v;
}

TEST(Mesh, AsciiStlCubeHasItsHullAndBounds) {
  const auto m = Mesh::parse(cube_stl(), "cube.stl");
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_EQ(m->hull_vertices.size(), 8u);
  EXPECT_NEAR(hull_volume(*m), 1.0, 1e-9);  // outward faces give a positive volume
  EXPECT_TRUE(m->min.isApprox(Eigen::Vector3d::Constant(-0.5)));
  EXPECT_TRUE(m->max.isApprox(Eigen::Vector3d::Constant(0.5)));
}

TEST(Mesh, ScaleMultipliesCoordinatesAndMirroringKeepsFacesOutward) {
  const auto m = Mesh::parse(cube_stl(), "cube.stl", {0.001, 2.0, 3.0});
  EXPECT_NEAR(m->max.x(), 0.0005, 1e-12);
  EXPECT_NEAR(m->max.z(), 1.5, 1e-12);
  EXPECT_NEAR(hull_volume(*m), 0.006, 1e-9);
  const auto mirrored = Mesh::parse(cube_stl(), "cube.stl", {-1.0, 1.0, 1.0});
  for (const auto& t : mirrored->triangles) {  // every face normal points away from the centre
    const auto& v = mirrored->vertices;
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    EXPECT_GT(n.dot(v[t[0]] + v[t[1]] + v[t[2]]), 0.0);
  }
}

TEST(Mesh, BinaryStlFromTheVendorPackage) {
  const auto m = Mesh::parse(read(kVendor + "collision/link_1.stl"), "link_1.stl");
  EXPECT_GT(m->triangles.size(), 100u);
  EXPECT_GE(m->hull_vertices.size(), 4u);
  // Every vertex lies inside the hull (on the inner side of every hull face).
  for (const auto& p : m->vertices)
    for (const auto& t : m->hull_triangles) {
      const auto& h = m->hull_vertices;
      const Eigen::Vector3d n = (h[t[1]] - h[t[0]]).cross(h[t[2]] - h[t[0]]).normalized();
      ASSERT_LE(n.dot(p - h[t[0]]), 1e-9);
    }
  // The IRB 1600 turret is about 0.3-0.5 m across, in metres.
  EXPECT_GT((m->max - m->min).maxCoeff(), 0.2);
  EXPECT_LT((m->max - m->min).maxCoeff(), 1.0);
}

double volume_of(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& triangles) {
  double sum = 0;
  for (const auto& t : triangles) sum += v[t[0]].dot(v[t[1]].cross(v[t[2]])) / 6.0;
  return sum;
}

/// How far p lies outside the convex polytope of outward `triangles` (negative inside).
double outside(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& triangles,
               const Eigen::Vector3d& p) {
  double most = -1e300;
  for (const auto& t : triangles) {
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    if (n.norm() < 1e-14) continue;
    most = std::max(most, n.normalized().dot(p - v[t[0]]));
  }
  return most;
}

TEST(Mesh, OuterPolytopeHasFewCornersAndContainsTheMesh) {
  for (const char* file : {"base_link.stl", "link_1.stl", "link_3.stl", "link_4.stl", "link_5.stl", "link_6.stl"}) {
    SCOPED_TRACE(file);
    const auto m = Mesh::parse(read(kVendor + "collision/" + file), file);
    ASSERT_GT(m->hull_vertices.size(), Mesh::kOuterVertices);  // else the outer polytope is the hull
    EXPECT_LE(m->outer_vertices.size(), Mesh::kOuterVertices);
    EXPECT_GE(m->outer_vertices.size(), 8u);
    for (const auto& p : m->vertices) ASSERT_LE(outside(m->outer_vertices, m->outer_triangles, p), 1e-9);
    for (const auto& p : m->vertices)
      for (const auto& plane : m->outer_planes) ASSERT_LE(plane.normal.dot(p) - plane.offset, 1e-9);
    // Close to the hull: a few percent more volume, its corners within a few centimetres.
    const double hull = volume_of(m->hull_vertices, m->hull_triangles);
    const double outer = volume_of(m->outer_vertices, m->outer_triangles);
    EXPECT_GE(outer, hull * (1 - 1e-9));
    EXPECT_LT(outer, hull * 1.06);
    for (const auto& c : m->outer_vertices) EXPECT_LT(outside(m->hull_vertices, m->hull_triangles, c), 0.03);
  }
  // A small hull is its own outer polytope.
  const auto cube = Mesh::parse(cube_stl(), "cube.stl");
  EXPECT_EQ(cube->outer_vertices.size(), 8u);
  EXPECT_NEAR(volume_of(cube->outer_vertices, cube->outer_triangles), 1.0, 1e-9);
}

TEST(Mesh, OuterPolytopeOfRoundShapesStaysClose) {
  // 2000 points on an ellipsoid and on a cylinder: hulls of hundreds of corners. A curved
  // surface costs the most planes: the ellipsoid keeps about 11% more volume.
  Rng rng(11);
  for (int shape = 0; shape < 2; ++shape) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 2000; ++i) {
      const double a = rng.uniform(0, 2 * M_PI), z = rng.uniform(-1, 1);
      if (shape == 0)
        points.emplace_back(0.3 * std::sqrt(1 - z * z) * std::cos(a), 0.1 * std::sqrt(1 - z * z) * std::sin(a),
                            0.2 * z);
      else
        points.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), i % 2 ? 0.4 : 0.0);
    }
    std::vector<std::array<int, 3>> triangles{{0, 1, 2}};
    const auto m = Mesh::from_triangles(points, triangles, "round");
    EXPECT_LE(m->outer_vertices.size(), Mesh::kOuterVertices);
    for (const auto& p : points) ASSERT_LE(outside(m->outer_vertices, m->outer_triangles, p), 1e-9);
    const double hull = volume_of(m->hull_vertices, m->hull_triangles);
    EXPECT_LT(volume_of(m->outer_vertices, m->outer_triangles), hull * (shape == 0 ? 1.15 : 1.08)) << "shape " << shape;
    // Grown by 2 cm: every point pushed 2 cm out in any direction stays inside.
    const auto grown = m->inflated(0.02);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
      ASSERT_LE(outside(grown->hull_vertices, grown->hull_triangles, points[i] + 0.02 * d), 1e-9);
    }
  }
}

TEST(Mesh, ObjPlyAndColladaAreRead) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  EXPECT_EQ(Mesh::parse(obj, "tetra.obj")->triangles.size(), 4u);
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_EQ(Mesh::parse(ply, "tetra.ply")->triangles.size(), 4u);
  // COLLADA, Z_UP, in centimetres: z stays up (no Y-up turn) and the unit scales to metres.
  const std::string dae = R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="g"><mesh>
  <source id="p"><float_array id="pa" count="12">0 0 0 100 0 0 0 100 0 0 0 200</float_array>
   <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
   <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
  const auto m = Mesh::parse(dae, "tetra.dae");
  EXPECT_EQ(m->triangles.size(), 4u);
  EXPECT_NEAR(m->max.z(), 2.0, 1e-6);  // 200 cm along z, still along z
  EXPECT_NEAR(m->max.x(), 1.0, 1e-6);
}

TEST(Mesh, BadDataIsAnInputErrorNamingTheFile) {
  auto error_of = [](const std::string& data, const std::string& name) -> std::string {
    try {
      Mesh::parse(data, name);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("", "empty.stl").find("empty.stl: the mesh file is empty"), std::string::npos);
  EXPECT_NE(error_of("this is not a mesh at all", "junk.stl").find("junk.stl"), std::string::npos);
  EXPECT_NE(error_of(cube_stl("nan 0 0"), "nan.stl").find("finite"), std::string::npos)
      << error_of(cube_stl("nan 0 0"), "nan.stl");
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n", "lines.obj").find("lines.obj"), std::string::npos);
  const std::string flat = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";  // a zero-thickness plate
  EXPECT_EQ(error_of(flat, "plate.obj"), "");  // its hull is joggled to a sliver, not refused
  EXPECT_NE(error_of(std::string(Mesh::kMaxFileBytes + 1, ' '), "huge.stl").find("MB"), std::string::npos);
}

TEST(Mesh, InflatedHullContainsTheGrownShape) {
  const auto m = Mesh::parse(cube_stl(), "cube.stl");
  const auto grown = m->inflated(0.1);
  EXPECT_GE(grown->max.x(), 0.6 - 1e-9);
  EXPECT_LE(grown->max.x(), 0.6 + 1e-9);                    // a cube grown by a cube: exactly the margin
  EXPECT_NEAR(hull_volume(*grown), 1.2 * 1.2 * 1.2, 1e-6);  // a cube grown by a cube: exact
  EXPECT_EQ(m->inflated(0.1), grown);                       // computed once
  const Shape s = Shape::from_mesh(m).inflated(0.1);
  EXPECT_EQ(s.kind, Shape::Kind::kMesh);
  EXPECT_EQ(s.mesh, grown);
  EXPECT_EQ(Shape::from_mesh(m).hull_points().size(), 8u);
  EXPECT_NEAR(Shape::from_mesh(m).half_height(), 0.5, 1e-12);
}

TEST(Mesh, PolygonsBecomeFansAndPointsAndLinesAreDropped) {
  // A unit square as one quad, plus a line and a point: two triangles, four vertices.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nl 1 5\np 5\n";
  const auto m = Mesh::parse(obj, "square.obj");
  EXPECT_EQ(m->triangles.size(), 2u);
  EXPECT_NEAR((m->max - m->min).head<2>().minCoeff(), 1.0, 1e-12);
  // An STL repeats every corner per triangle: corners at one position are one vertex.
  EXPECT_EQ(Mesh::parse(cube_stl(), "cube.stl")->vertices.size(), 8u);
  const std::string lines_only = "v 0 0 0\nv 1 0 0\nl 1 2\n";
  EXPECT_THROW(Mesh::parse(lines_only, "lines.obj"), InputError);
}

// Inputs that once crashed or aborted a reader (tests/fuzz/regressions/fuzz_mesh; the first
// byte picks the format as in fuzz_mesh.cpp): each is now a mesh or an InputError.
TEST(Mesh, FuzzRegressionsAreMeshesOrInputErrors) {
  const char* const names[] = {"fuzz.stl", "fuzz.obj", "fuzz.ply", "fuzz.dae"};
  int seen = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(GTAMP_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_mesh")) {
    const std::string bytes = read(e.path().string());
    ASSERT_FALSE(bytes.empty()) << e.path();
    ++seen;
    try {
      (void)Mesh::parse(bytes.substr(1), names[static_cast<unsigned char>(bytes[0]) % 4]);
    } catch (const InputError&) {
    }
  }
  EXPECT_GE(seen, 1);
}

}  // namespace
}  // namespace gtamp
