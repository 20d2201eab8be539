// Writes the starting corpus of every fuzz target into DIR/<target>/: the project's own
// examples, robots and maps, and the daemons' payloads for examples/tiny.json.
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "gtamp/core/mesh.hpp"
#include "gtamp/grounding/grounding.hpp"
#include "gtamp/master/backend.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/service/codec.hpp"
#include "navigation.pb.h"

namespace fs = std::filesystem;
using namespace gtamp;

namespace {

const fs::path kSource = GTAMP_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

void copy_files(const fs::path& from, const std::string& ext, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from))
    if (e.path().extension() == ext) write(to, e.path().filename().string(), read(e.path()));
}

/// A unit cube in each format the mesh target picks by its first byte.
void mesh_seeds(const fs::path& dir) {
  const auto cube =
      Mesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                           {{0, 2, 1},
                            {0, 3, 2},
                            {4, 5, 6},
                            {4, 6, 7},
                            {0, 1, 5},
                            {0, 5, 4},
                            {1, 2, 6},
                            {1, 6, 5},
                            {2, 3, 7},
                            {2, 7, 6},
                            {3, 0, 4},
                            {3, 4, 7}},
                           "cube");
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  auto* mesh = new aiMesh();
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = static_cast<unsigned>(cube->vertices.size());
  mesh->mVertices = new aiVector3D[mesh->mNumVertices];
  for (unsigned i = 0; i < mesh->mNumVertices; ++i)
    mesh->mVertices[i] =
        aiVector3D(static_cast<float>(cube->vertices[i].x()), static_cast<float>(cube->vertices[i].y()),
                   static_cast<float>(cube->vertices[i].z()));
  mesh->mNumFaces = static_cast<unsigned>(cube->triangles.size());
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    mesh->mFaces[f].mNumIndices = 3;
    mesh->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) mesh->mFaces[f].mIndices[k] = static_cast<unsigned>(cube->triangles[f][k]);
  }
  scene.mMeshes = new aiMesh* [1] { mesh };
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  // Byte 0 picks the format: 0 STL, 1 OBJ, 2 PLY, 3 DAE (fuzz_mesh.cpp).
  const std::pair<const char*, char> formats[] = {{"stl", 0}, {"stlb", 0}, {"obj", 1},
                                                  {"ply", 2}, {"plyb", 2}, {"collada", 3}};
  Assimp::Exporter exporter;
  for (const auto& [id, byte] : formats) {
    const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, id);
    if (!blob) {
      std::fprintf(stderr, "fuzz_seeds: assimp cannot export %s: %s\n", id, exporter.GetErrorString());
      continue;
    }
    write(dir, std::string("cube_") + id,
          std::string(1, byte) + std::string(static_cast<const char*>(blob->data), blob->size));
  }
}

std::string tagged(char kind, const google::protobuf::Message& m) {
  return std::string(1, kind) + m.SerializeAsString();
}

void payload_seeds(const fs::path& dir) {
  const std::string tiny = (kSource / "examples/tiny.json").string();
  const proto::SubmitRequest submit = service::read_submission(tiny, 10, true);
  const Scene scene = Scene::from_received(submit.problem(), "tiny");
  const proto::PredicateTable table = compute_predicates(scene, Deadline::in(120));
  std::vector<int> targets;
  for (const auto& [object, region] : scene.goal()) targets.push_back(object);
  const SkeletonBatch batch = solve_skeleton_batch(scene, table, targets, {}, Deadline::in(60));

  write(dir, "submit", tagged(0, submit));
  proto::ProblemBundle bundle;
  *bundle.mutable_problem() = submit.problem();
  *bundle.mutable_predicates() = table;
  bundle.set_predicates_known(true);
  write(dir, "bundle", tagged(1, bundle));
  proto::SkeletonJob sj;
  sj.mutable_targets()->Add(targets.begin(), targets.end());
  write(dir, "skeleton_job", tagged(2, sj));
  proto::SkeletonReply sr;
  for (const auto& s : batch.skeletons) *sr.add_skeletons() = service::skeleton_to_proto(s);
  write(dir, "skeleton_reply", tagged(4, sr));
  if (!batch.skeletons.empty()) {
    proto::GroundJob gj;
    gj.mutable_targets()->Add(targets.begin(), targets.end());
    *gj.mutable_skeleton() = service::skeleton_to_proto(batch.skeletons.front());
    gj.set_seed(1);
    const GroundingResult g = ground_skeleton(scene, *batch.graph, batch.skeletons.front(), {}, 1, Deadline::in(60));
    *gj.mutable_future() = to_plan(scene, g.sequence);
    write(dir, "ground_job", tagged(3, gj));
    write(dir, "ground_reply", tagged(5, service::grounding_to_proto(scene, g)));
  }
  proto::NavigationJob nj;
  *nj.mutable_problem() =
      nav::load_navigation_problem((kSource / "examples/navigation/scenario1_short_cheap.yaml").string(), 1);
  write(dir, "navigation_job", tagged(6, nj));
  write(dir, "predicate_table", tagged(7, table));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* name : {"tiny.json", "packaging.json", "box_moving.json", "roof_bolting_1.json"}) {
    proto::Problem p;
    read_json_file((kSource / "examples" / name).string(), p);
    write(out / "fuzz_problem_json", std::string("raw_") + name, read(kSource / "examples" / name));
    inline_files(p, (kSource / "examples").string());
    write(out / "fuzz_problem_json", name, to_json(p));
  }
  write(out / "fuzz_plan_json", "tiny_plan.json", read(kSource / "examples/tiny_plan.json"));
  copy_files(kSource / "examples/navigation", ".yaml", out / "fuzz_map_yaml");
  copy_files(kSource / "robots", ".urdf", out / "fuzz_urdf");
  copy_files(kSource / "robots/tools", ".urdf", out / "fuzz_urdf");
  copy_files(kSource / "robots/vendor/abb_irb1600_support/urdf", ".urdf", out / "fuzz_urdf");
  mesh_seeds(out / "fuzz_mesh");
  payload_seeds(out / "fuzz_dds_payload");
  std::printf("fuzz_seeds: corpus written to %s\n", out.c_str());
  return 0;
}
