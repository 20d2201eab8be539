#pragma once
/// Triangle meshes (robot links and objects from STL, OBJ, DAE, PLY files) with their convex
/// hulls. Immutable once loaded; shapes share them by pointer.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gtamp {

/// A face plane of a convex polytope: normal . x <= offset inside (unit outward normal).
struct HullPlane {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

struct Mesh {
  std::string source;                     ///< where it came from (file or URI), for messages
  std::vector<Eigen::Vector3d> vertices;  ///< scaled, in the mesh frame (m)
  std::vector<std::array<int, 3>> triangles;
  std::vector<Eigen::Vector3d> hull_vertices;      ///< the convex hull of `vertices`
  std::vector<std::array<int, 3>> hull_triangles;  ///< outward-facing, indices into hull_vertices
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  ///< bounding box
  /// A convex polytope of at most kOuterVertices corners that contains the hull, made of some
  /// of the hull's face planes (the hull itself when that is small enough). The planner checks
  /// meshes as this polytope: a collision query's support search on a few dozen corners is
  /// several times faster than on a hull of hundreds.
  std::vector<Eigen::Vector3d> outer_vertices;
  std::vector<std::array<int, 3>> outer_triangles;  ///< outward-facing, indices into outer_vertices
  std::vector<HullPlane> outer_planes;              ///< its planes (some may be redundant)

  /// Files larger than this are refused before they are read.
  static constexpr std::size_t kMaxFileBytes = 64u << 20;
  /// Meshes with more triangles than this are refused.
  static constexpr std::size_t kMaxTriangles = 2'000'000;
  /// Corners the outer polytope may have, and how far (m) a corner may lie outside the hull
  /// before another plane cuts it off.
  static constexpr std::size_t kOuterVertices = 64;
  static constexpr double kOuterTolerance = 0.002;

  /// Parses a mesh file's contents with assimp. `name` (a file name or URI) gives the format
  /// by its extension and names the mesh in errors; `scale` multiplies the coordinates.
  /// Throws InputError (file `name`) when the data is empty, too large, not a mesh this
  /// build reads, has no triangles or has non-finite vertices.
  static std::shared_ptr<const Mesh> parse(const std::string& data, const std::string& name,
                                           const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  /// How long the reader (a child process) may spend on one file before the file is refused
  /// as an input error; 20 s unless set. Process-wide.
  static void set_reader_timeout(double seconds);
  /// Builds a mesh from vertices and triangles (hull and bounds computed); throws InputError
  /// like parse().
  static std::shared_ptr<const Mesh> from_triangles(std::vector<Eigen::Vector3d> vertices,
                                                    std::vector<std::array<int, 3>> triangles, const std::string& name);

  /// A convex mesh containing this one grown by `margin` (m) on every side: the outer
  /// polytope with every plane pushed out by `margin` (so it contains the Minkowski sum with a
  /// ball of that radius). Its triangles, hull and outer polytope are that polytope.
  std::shared_ptr<const Mesh> inflated_hull(double margin) const;
  /// inflated_hull(margin), computed once per margin (> 0). Padding a mesh makes it convex:
  /// the planner checks padded robot links as convex hulls in any case.
  std::shared_ptr<const Mesh> inflated(double margin) const;

  /// Something derived from this mesh (say, a collision library's geometry), made once per
  /// key by `make` and then shared. Thread-safe.
  std::shared_ptr<const void> derived(int key, const std::function<std::shared_ptr<const void>()>& make) const;

  struct Cache;
  std::shared_ptr<Cache> cache;  ///< what inflated() and derived() made; not shared by copies
};

/// The convex hull of a point set by qhull: outward triangles over the returned vertices, and
/// when `planes` is given, its face planes. Flat or collinear sets get a hull of slight
/// thickness (qhull's joggle). Throws std::invalid_argument for fewer than four points or
/// non-finite ones.
void convex_hull(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& hull_vertices,
                 std::vector<std::array<int, 3>>& hull_triangles, std::vector<HullPlane>* planes = nullptr);

}  // namespace gtamp
