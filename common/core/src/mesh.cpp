#include "gtamp/core/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Geometry>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "gtamp/core/error.hpp"

namespace gtamp {

struct Mesh::Cache {
  std::mutex mutex;
  std::vector<std::pair<double, std::shared_ptr<const Mesh>>> inflated;
  std::map<int, std::shared_ptr<const void>> derived;
};

namespace {

std::string extension_of(const std::string& name) {
  const auto dot = name.find_last_of('.');
  const auto slash = name.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// Runs qhull once with `options`; false when it fails (flat input, say). `planes`, when
/// given, gets the hull's face planes, one per (merged) facet.
bool run_qhull(const std::vector<double>& coordinates, int count, const char* options,
               std::vector<Eigen::Vector3d>& hull_vertices, std::vector<std::array<int, 3>>& hull_triangles,
               std::vector<HullPlane>* planes = nullptr) {
  static FILE* sink = std::fopen("/dev/null", "w");  // qhull prints its errors there
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, sink);
  std::vector<double> points = coordinates;  // qhull may write into them
  const int code = qh_new_qhull(qh, 3, count, points.data(), False, const_cast<char*>(options), nullptr, sink);
  bool ok = code == 0;
  if (ok) {
    std::map<int, int> index;  // input point id -> hull vertex index
    hull_vertices.clear();
    hull_triangles.clear();
    if (planes) planes->clear();
    facetT* facet;
    FORALLfacets {
      const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      // Triangulated pieces of one merged facet share its hyperplane (normal . x + offset = 0).
      if (planes && (planes->empty() || (planes->back().normal - normal).norm() > 1e-12 ||
                     std::abs(planes->back().offset + facet->offset) > 1e-12))
        planes->push_back({normal, -facet->offset});
      std::array<int, 3> t{};
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k == 3) break;
        const int id = qh_pointid(qh, vertex->point);
        auto [it, added] = index.emplace(id, static_cast<int>(hull_vertices.size()));
        if (added) hull_vertices.emplace_back(coordinates[3 * id], coordinates[3 * id + 1], coordinates[3 * id + 2]);
        t[k++] = it->second;
      }
      if (k != 3) continue;
      const Eigen::Vector3d& a = hull_vertices[t[0]];
      if ((hull_vertices[t[1]] - a).cross(hull_vertices[t[2]] - a).dot(normal) < 0) std::swap(t[1], t[2]);
      hull_triangles.push_back(t);
    }
    ok = hull_triangles.size() >= 4;
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  return ok;
}

/// Hull of `points` with its face planes; false when qhull finds none.
bool hull_with_planes(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& vertices,
                      std::vector<std::array<int, 3>>& triangles, std::vector<HullPlane>& planes) {
  if (points.size() < 4) return false;
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) return false;
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }
  return run_qhull(coordinates, static_cast<int>(points.size()), "qhull Qt", vertices, triangles, &planes);
}

/// The polytope {x : normal . x <= offset for every plane}, by duality about `inside`, a point
/// strictly inside every plane: each plane becomes the point normal / slack, and each face of
/// those points' hull a corner. False when the intersection is unbounded or qhull fails.
bool intersect_halfspaces(const std::vector<HullPlane>& planes, const Eigen::Vector3d& inside,
                          std::vector<Eigen::Vector3d>& vertices, std::vector<std::array<int, 3>>& triangles,
                          std::vector<HullPlane>& faces) {
  std::vector<Eigen::Vector3d> dual;
  dual.reserve(planes.size());
  for (const auto& p : planes) {
    const double slack = p.offset - p.normal.dot(inside);
    if (!(slack > 0.0)) return false;
    dual.push_back(p.normal / slack);
  }
  std::vector<Eigen::Vector3d> dual_vertices;
  std::vector<std::array<int, 3>> dual_triangles;
  std::vector<HullPlane> dual_faces;
  if (!hull_with_planes(dual, dual_vertices, dual_triangles, dual_faces)) return false;
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(dual_faces.size());
  for (const auto& f : dual_faces) {
    if (!(f.offset > 1e-12)) return false;  // the origin on the dual hull: unbounded
    corners.push_back(inside + f.normal / f.offset);
  }
  return hull_with_planes(corners, vertices, triangles, faces);
}

/// How far `p` lies outside the hull's planes (negative inside).
double excess(const std::vector<HullPlane>& planes, const Eigen::Vector3d& p, std::size_t* worst = nullptr) {
  double most = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const double e = planes[i].normal.dot(p) - planes[i].offset;
    if (e > most) {
      most = e;
      if (worst) *worst = i;
    }
  }
  return most;
}

/// Fills the mesh's outer polytope: from the six planes of the bounding box, adds the hull face
/// that cuts off the corner lying farthest outside the hull, while that corner is more than
/// Mesh::kOuterTolerance out and the corners stay within Mesh::kOuterVertices. The hull itself
/// when it is small enough, or when the intersection fails numerically.
void fill_outer_polytope(Mesh& m, const std::vector<HullPlane>& hull_planes) {
  auto use_hull = [&] {
    m.outer_vertices = m.hull_vertices;
    m.outer_triangles = m.hull_triangles;
    m.outer_planes = hull_planes;
  };
  if (m.hull_vertices.size() <= Mesh::kOuterVertices || hull_planes.empty()) return use_hull();
  Eigen::Vector3d lo = m.hull_vertices.front(), hi = lo, inside = Eigen::Vector3d::Zero();
  for (const auto& v : m.hull_vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    inside += v;
  }
  inside /= static_cast<double>(m.hull_vertices.size());
  std::vector<HullPlane> planes;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    planes.push_back({e, hi[axis]});
    planes.push_back({-e, -lo[axis]});
  }
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<HullPlane> faces;
  if (!intersect_halfspaces(planes, inside, vertices, triangles, faces)) return use_hull();
  for (std::size_t round = 0; round < hull_planes.size(); ++round) {
    double worst_excess = 0.0;
    std::size_t worst_plane = 0;
    for (const auto& v : vertices) {
      std::size_t plane = 0;
      const double e = excess(hull_planes, v, &plane);
      if (e > worst_excess) {
        worst_excess = e;
        worst_plane = plane;
      }
    }
    if (worst_excess <= Mesh::kOuterTolerance) break;
    std::vector<HullPlane> more = planes;
    more.push_back(hull_planes[worst_plane]);
    std::vector<Eigen::Vector3d> more_vertices;
    std::vector<std::array<int, 3>> more_triangles;
    std::vector<HullPlane> more_faces;
    if (!intersect_halfspaces(more, inside, more_vertices, more_triangles, more_faces)) return use_hull();
    if (more_vertices.size() > Mesh::kOuterVertices) break;
    planes = std::move(more);
    vertices = std::move(more_vertices);
    triangles = std::move(more_triangles);
    faces = std::move(more_faces);
  }
  // The planes hold the hull by construction; the corners computed from them must too.
  for (const auto& v : m.hull_vertices)
    if (excess(faces, v) > 1e-9) return use_hull();
  m.outer_vertices = std::move(vertices);
  m.outer_triangles = std::move(triangles);
  m.outer_planes = std::move(planes);
}

void compute_bounds(Mesh& m) {
  m.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  m.max = -m.min;
  for (const auto& v : m.vertices) {
    m.min = m.min.cwiseMin(v);
    m.max = m.max.cwiseMax(v);
  }
}

}  // namespace

void convex_hull(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& hull_vertices,
                 std::vector<std::array<int, 3>>& hull_triangles, std::vector<HullPlane>* planes) {
  if (points.size() < 4) throw std::invalid_argument("a convex hull needs at least four points");
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("a convex hull needs finite points");
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }
  const int count = static_cast<int>(points.size());
  // Triangulated output; flat input (a plate of zero thickness) needs the joggle instead.
  if (run_qhull(coordinates, count, "qhull Qt", hull_vertices, hull_triangles, planes)) return;
  if (run_qhull(coordinates, count, "qhull QJ", hull_vertices, hull_triangles, planes)) return;
  throw std::invalid_argument("qhull found no hull (all points coincide or lie on a line)");
}

std::shared_ptr<const Mesh> Mesh::from_triangles(std::vector<Eigen::Vector3d> vertices,
                                                 std::vector<std::array<int, 3>> triangles, const std::string& name) {
  if (triangles.empty()) throw InputError(name, "", "the mesh has no triangles");
  if (triangles.size() > kMaxTriangles)
    throw InputError(name, "",
                     "the mesh has " + std::to_string(triangles.size()) + " triangles; at most " +
                         std::to_string(kMaxTriangles) + " are accepted (decimate it)");
  for (const auto& v : vertices)
    if (!v.allFinite()) throw InputError(name, "", "the mesh has a vertex that is not a finite number");
  for (const auto& t : triangles)
    for (int i : t)
      if (i < 0 || i >= static_cast<int>(vertices.size()))
        throw InputError(name, "", "a triangle names a missing vertex");
  auto mesh = std::make_shared<Mesh>();
  mesh->cache = std::make_shared<Cache>();
  mesh->source = name;
  mesh->vertices = std::move(vertices);
  mesh->triangles = std::move(triangles);
  compute_bounds(*mesh);
  std::vector<HullPlane> hull_planes;
  try {
    convex_hull(mesh->vertices, mesh->hull_vertices, mesh->hull_triangles, &hull_planes);
  } catch (const std::invalid_argument& e) {
    throw InputError(name, "", std::string("the mesh is degenerate: ") + e.what());
  }
  fill_outer_polytope(*mesh, hull_planes);
  return mesh;
}

namespace {

/// Triangles and vertices (unscaled) as a mesh file gives them.
struct RawMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

RawMesh read_with_assimp(const std::string& data, const std::string& name) {
  Assimp::Importer importer;
  // No assimp post-processing but PreTransformVertices: Debian's assimp keeps its internal
  // asserts, and its Triangulate step aborts the process on some malformed files. Faces are
  // triangulated and vertices joined below instead.
  const aiScene* scene = importer.ReadFileFromMemory(data.data(), data.size(), 0, extension_of(name).c_str());
  if (!scene || !scene->mRootNode)
    throw InputError(name, "", std::string("not a mesh that can be read: ") + importer.GetErrorString());
  // Assimp turns Z-up files (COLLADA) to Y-up through the root node; ROS keeps z up, so
  // only the root's scale (COLLADA's <unit>) is kept.
  aiVector3D root_scale, root_position;
  aiQuaternion root_rotation;
  scene->mRootNode->mTransformation.Decompose(root_scale, root_rotation, root_position);
  scene->mRootNode->mTransformation = aiMatrix4x4(root_scale, aiQuaternion(), aiVector3D());
  scene = importer.ApplyPostProcessing(aiProcess_PreTransformVertices);
  if (!scene) throw InputError(name, "", std::string("not a mesh that can be read: ") + importer.GetErrorString());

  // Vertices at the same position are one (as STL repeats them per triangle); faces of more
  // than three corners become fans, points and lines are dropped (a file with only those has
  // no triangles: error later).
  RawMesh out;
  std::map<std::array<float, 3>, int> vertex_index;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!mesh->mVertices) continue;
    std::vector<int> index(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InputError(name, "", "the mesh has a vertex that is not a finite number");
      const auto [it, added] = vertex_index.try_emplace({p.x, p.y, p.z}, static_cast<int>(out.vertices.size()));
      if (added) out.vertices.emplace_back(p.x, p.y, p.z);
      index[v] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3 || !face.mIndices) continue;
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices) throw InputError(name, "", "a face names a missing vertex");
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
        out.triangles.push_back({index[face.mIndices[0]], index[face.mIndices[k]], index[face.mIndices[k + 1]]});
      if (out.triangles.size() > Mesh::kMaxTriangles) break;
    }
  }
  return out;
}

/// How long a mesh reader child may take before it is killed (Mesh::set_reader_timeout).
std::atomic<int> reader_timeout_ms{20'000};

void write_all(int fd, const void* bytes, std::size_t size) {
  const char* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      ::_exit(3);
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

/// read_with_assimp() in a child process: assimp 5.2 crashes, aborts on assertions or loops
/// on some malformed files, and a mesh may come from any client. A child that dies or takes
/// over 20 s costs only itself; the caller gets an InputError. The child writes a status
/// byte (0: mesh, 1: error text), then the counts and the arrays.
RawMesh read_in_child(const std::string& data, const std::string& name) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("mesh reader: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("mesh reader: fork failed");
  }
  if (pid == 0) {
    // A crash here ends only this child, at once: no handler inherited from the parent (a
    // sanitizer's or a fuzzer's report, a daemon's) runs for it.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
    ::close(fds[0]);
    try {
      const RawMesh m = read_with_assimp(data, name);
      const std::uint64_t counts[2] = {m.vertices.size(), m.triangles.size()};
      write_all(fds[1], "\0", 1);
      write_all(fds[1], counts, sizeof counts);
      write_all(fds[1], m.vertices.data(), m.vertices.size() * sizeof(Eigen::Vector3d));
      write_all(fds[1], m.triangles.data(), m.triangles.size() * sizeof(std::array<int, 3>));
    } catch (const std::exception& e) {
      write_all(fds[1], "\1", 1);
      write_all(fds[1], e.what(), std::strlen(e.what()));
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string bytes;
  bool timed_out = false;
  char buffer[1 << 16];
  const int timeout_ms = reader_timeout_ms.load();
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    pollfd pfd{fds[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(std::max<long>(0, left.count())));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      timed_out = true;
      break;
    }
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) throw InputError(name, "", "the mesh reader took over " + number_text(timeout_ms / 1000.0) + " s");
  if (WIFSIGNALED(status))
    throw InputError(
        name, "",
        "not a mesh that can be read: the reader crashed on it (signal " + std::to_string(WTERMSIG(status)) + ")");
  if (bytes.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(name, "", "not a mesh that can be read: the reader stopped without a result");
  if (bytes[0] == 1) {  // the child's InputError(name, "", message): its text is "name: message"
    std::string message = bytes.substr(1);
    if (message.rfind(name + ": ", 0) == 0) message.erase(0, name.size() + 2);
    throw InputError(name, "", message);
  }
  RawMesh m;
  std::uint64_t counts[2];
  if (bytes.size() < 1 + sizeof counts) throw std::runtime_error("mesh reader: short reply");
  std::memcpy(counts, bytes.data() + 1, sizeof counts);
  const std::size_t vertex_bytes = counts[0] * sizeof(Eigen::Vector3d);
  const std::size_t triangle_bytes = counts[1] * sizeof(std::array<int, 3>);
  if (bytes.size() != 1 + sizeof counts + vertex_bytes + triangle_bytes)
    throw std::runtime_error("mesh reader: reply of the wrong size");
  m.vertices.resize(counts[0]);
  m.triangles.resize(counts[1]);
  const char* at = bytes.data() + 1 + sizeof counts;
  for (auto& v : m.vertices) {
    std::memcpy(v.data(), at, sizeof(Eigen::Vector3d));
    at += sizeof(Eigen::Vector3d);
  }
  if (triangle_bytes > 0) std::memcpy(m.triangles.data(), at, triangle_bytes);
  return m;
}

}  // namespace

void Mesh::set_reader_timeout(double seconds) {
  reader_timeout_ms = static_cast<int>(std::clamp(seconds, 0.001, 3600.0) * 1000.0);
}

std::shared_ptr<const Mesh> Mesh::parse(const std::string& data, const std::string& name,
                                        const Eigen::Vector3d& scale) {
  if (data.empty()) throw InputError(name, "", "the mesh file is empty");
  if (data.size() > kMaxFileBytes)
    throw InputError(name, "",
                     "the mesh file has " + std::to_string(data.size() >> 20) + " MB; at most " +
                         std::to_string(kMaxFileBytes >> 20) + " MB are accepted (decimate it)");
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    throw InputError(name, "scale", "scale must be finite and non-zero");
  RawMesh raw = read_in_child(data, name);
  for (auto& v : raw.vertices) v = v.cwiseProduct(scale);
  // Negative scales mirror the mesh; keep its faces outward.
  if (scale.prod() < 0)
    for (auto& t : raw.triangles) std::swap(t[1], t[2]);
  return from_triangles(std::move(raw.vertices), std::move(raw.triangles), name);
}

std::shared_ptr<const Mesh> Mesh::inflated_hull(double margin) const {
  auto grown = std::make_shared<Mesh>();
  grown->cache = std::make_shared<Cache>();
  grown->source = source;
  // The outer polytope's planes pushed out by `margin`; the corners of a cube around each
  // corner when that intersection fails numerically.
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (const auto& v : outer_vertices) inside += v;
  inside /= static_cast<double>(std::max<std::size_t>(1, outer_vertices.size()));
  std::vector<HullPlane> planes = outer_planes;
  for (auto& p : planes) p.offset += margin;
  std::vector<HullPlane> faces;
  if (planes.empty() || !intersect_halfspaces(planes, inside, grown->hull_vertices, grown->hull_triangles, faces)) {
    std::vector<Eigen::Vector3d> points;
    points.reserve(8 * outer_vertices.size());
    for (const auto& v : outer_vertices)
      for (int i = 0; i < 8; ++i)
        points.push_back(v + margin * Eigen::Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    convex_hull(points, grown->hull_vertices, grown->hull_triangles, &planes);
  }
  grown->vertices = grown->hull_vertices;
  grown->triangles = grown->hull_triangles;
  grown->outer_vertices = grown->hull_vertices;
  grown->outer_triangles = grown->hull_triangles;
  grown->outer_planes = std::move(planes);
  compute_bounds(*grown);
  return grown;
}

std::shared_ptr<const Mesh> Mesh::inflated(double margin) const {
  if (!(margin > 0.0)) throw std::invalid_argument("Mesh::inflated needs a positive margin");
  std::lock_guard lock(cache->mutex);
  for (const auto& [m, mesh] : cache->inflated)
    if (m == margin) return mesh;
  cache->inflated.emplace_back(margin, inflated_hull(margin));
  return cache->inflated.back().second;
}

std::shared_ptr<const void> Mesh::derived(int key, const std::function<std::shared_ptr<const void>()>& make) const {
  std::lock_guard lock(cache->mutex);
  auto& slot = cache->derived[key];
  if (!slot) slot = make();
  return slot;
}

}  // namespace gtamp
