// `gtamp view`: one self-contained HTML page of a problem (and plan) for a browser. The page
// is the viewer bundle (tools/viewer, built by CMake next to this binary) plus the data as JSON.
#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/execution/text.hpp"
#include "gtamp/kinematics/resources.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "navigation.pb.h"

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw gtamp::InputError(path.string(), "file", "cannot open");
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {k[v >> 18], k[(v >> 12) & 63], i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=', '='};
  }
  return out;
}

using gtamp::execution::text::json_string;

std::string proto_json(const google::protobuf::Message& m) {
  std::string s;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  const auto status = google::protobuf::util::MessageToJsonString(m, &s, o);
  if (!status.ok()) throw std::runtime_error("JSON conversion failed: " + std::string(status.message()));
  return s;
}

// The viewer bundle: --viewer-js, $GTAMP_VIEWER_JS, next to this executable, or the build tree.
std::string find_bundle(const std::string& given) {
  if (!given.empty()) return read_file(given);  // named explicitly: no fallback
  std::vector<fs::path> tries;
  if (const char* env = std::getenv("GTAMP_VIEWER_JS")) tries.push_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    tries.push_back(exe.parent_path() / "gtamp-viewer.js");
    tries.push_back(exe.parent_path().parent_path() / "share" / "gtamp" / "gtamp-viewer.js");
  }
#ifdef GTAMP_VIEWER_JS
  tries.push_back(GTAMP_VIEWER_JS);
#endif
  for (const auto& p : tries)
    if (fs::is_regular_file(p)) return read_file(p);
  throw gtamp::InputError("gtamp-viewer.js", "file",
                          "viewer bundle not found (build the gtamp_viewer target, or set GTAMP_VIEWER_JS)");
}

// The mesh URIs of a URDF's <visual> elements, as written (the page draws visuals only).
std::vector<std::string> visual_mesh_uris(const std::string& xml) {
  static const std::regex visual_re(R"re(<visual\b[\s\S]*?</visual>)re");
  static const std::regex mesh_re(R"re(<mesh[^>]*filename\s*=\s*"([^"]+)")re");
  std::vector<std::string> uris;
  for (std::sregex_iterator v(xml.begin(), xml.end(), visual_re), end; v != end; ++v) {
    const std::string block = v->str();
    for (std::sregex_iterator m(block.begin(), block.end(), mesh_re); m != end; ++m) uris.push_back((*m)[1]);
  }
  return uris;
}

// Mesh files for the page, each once: "m0", "m1", .. -> base64, and per URDF its URIs -> keys.
struct PageMeshes {
  std::map<std::string, std::string> key_of;  // resolved file (or inlined URI) -> key
  std::string json;                           // "m0":"<base64>",..

  // Adds the visual meshes of one URDF; returns the JSON object {uri: key}.
  std::string add_urdf(const std::string& what, const std::string& xml, const fs::path& urdf_dir,
                       const google::protobuf::Map<std::string, std::string>& inlined,
                       const std::vector<std::string>& package_path) {
    std::string keys;
    std::set<std::string> seen;
    for (const auto& uri : visual_mesh_uris(xml)) {
      if (!seen.insert(uri).second) continue;
      std::string id, bytes;
      const auto in = inlined.find(uri);
      if (in != inlined.end()) {
        id = what + "\n" + uri;
        bytes = in->second;
      } else {
        try {
          const std::string file = gtamp::resolve_resource(uri, urdf_dir.string(), package_path);
          std::error_code ec;
          const fs::path canonical = fs::weakly_canonical(file, ec);
          id = ec ? file : canonical.string();
          if (!key_of.count(id)) bytes = read_file(file);
        } catch (const gtamp::InputError& e) {
          std::fprintf(stderr, "warning: %s: mesh %s left out: %s\n", what.c_str(), uri.c_str(), e.what());
          continue;
        }
      }
      auto [it, fresh] = key_of.emplace(id, "m" + std::to_string(key_of.size()));
      if (fresh) json += (json.empty() ? "" : ",") + json_string(it->second) + ":" + json_string(base64(bytes));
      keys += (keys.empty() ? "" : ",") + json_string(uri) + ":" + json_string(it->second);
    }
    return "{" + keys + "}";
  }
};

// Reads a URDF named by a problem (path relative to the problem's folder) unless inlined.
fs::path inline_urdf_text(const std::string& urdf_path, std::string* xml, const fs::path& base) {
  fs::path urdf = urdf_path;
  if (urdf.is_relative()) urdf = base / urdf;
  if (xml->empty()) *xml = read_file(urdf);
  return urdf.parent_path();
}

// Manipulation data: the problem with every URDF (arm and tool) inlined and each object mesh
// file in shape.mesh.data, the robots' visual meshes, coordinate names, plan, predicates.
std::string manipulation_data(const std::string& path, const std::string& plan_path, bool predicates, double budget) {
  const gtamp::Scene scene = gtamp::Scene::load(path);  // validates the problem, the URDFs and meshes
  gtamp::proto::Problem problem = scene.problem();
  const fs::path base = fs::path(path).parent_path();
  std::vector<std::string> package_path;
  for (const auto& folder : problem.package_path()) {
    const fs::path p = folder;
    package_path.push_back((p.is_relative() ? base / p : p).string());
  }
  for (const auto& folder : gtamp::package_path_from_env()) package_path.push_back(folder);

  PageMeshes meshes;
  std::string mesh_keys, coordinates;
  for (int i = 0; i < problem.robots_size(); ++i) {
    auto& r = *problem.mutable_robots(i);
    const fs::path dir = inline_urdf_text(r.urdf(), r.mutable_urdf_xml(), base);
    std::string keys = "\"arm\":" + meshes.add_urdf("robot " + r.name(), r.urdf_xml(), dir, r.files(), package_path);
    r.clear_files();  // in the page's mesh table instead
    if (r.has_tool()) {
      auto& t = *r.mutable_tool();
      const fs::path tool_dir = inline_urdf_text(t.urdf(), t.mutable_urdf_xml(), base);
      keys += ",\"tool\":" +
              meshes.add_urdf("robot " + r.name() + " tool", t.urdf_xml(), tool_dir, t.files(), package_path);
      t.clear_files();
    }
    mesh_keys += (mesh_keys.empty() ? "" : ",") + json_string(r.name()) + ":{" + keys + "}";
  }
  for (auto* list : {problem.mutable_fixed_objects(), problem.mutable_movable_objects()})
    for (auto& o : *list) {
      if (!o.shape().has_mesh() || !o.shape().mesh().data().empty()) continue;
      // Scene::load read this file already, so it resolves.
      const std::string file = gtamp::resolve_resource(o.shape().mesh().path(), base.string(), package_path);
      o.mutable_shape()->mutable_mesh()->set_data(read_file(file));  // base64 in the JSON
    }
  for (const auto& r : scene.robots()) {
    coordinates += (coordinates.empty() ? "" : ",") + json_string(r.name) + ":[";
    for (std::size_t j = 0; j < r.model->joints().size(); ++j)
      coordinates += (j ? "," : "") + json_string(r.model->joints()[j].name);
    coordinates += "]";
  }
  std::string out = "{\"kind\":\"manipulation\",\"title\":" + json_string(problem.name()) +
                    ",\"problem\":" + proto_json(problem) + ",\"meshes\":{" + meshes.json + "},\"mesh_keys\":{" +
                    mesh_keys + "},\"coordinates\":{" + coordinates + "}";
  if (!plan_path.empty()) {
    gtamp::proto::Plan plan;
    gtamp::read_json_file(plan_path, plan);
    out += ",\"plan\":" + proto_json(plan);
  }
  if (predicates) {
    const double b = budget > 0 ? budget : scene.settings().time_budget_s;
    out += ",\"predicates\":" + proto_json(gtamp::compute_predicates(scene, gtamp::Deadline::in(b)));
  }
  return out + "}";
}

std::string navigation_data(const std::string& path, const std::string& plan_path, std::uint64_t seed) {
  const auto problem = gtamp::nav::load_navigation_problem(path, seed);
  std::string out =
      "{\"kind\":\"navigation\",\"title\":" + json_string(problem.name()) + ",\"problem\":" + proto_json(problem);
  if (!plan_path.empty()) {
    gtamp::proto::NavigationPlan plan;
    const auto status = google::protobuf::util::JsonStringToMessage(read_file(plan_path), &plan);
    if (!status.ok()) throw gtamp::InputError(plan_path, "json", std::string(status.message()));
    out += ",\"plan\":" + proto_json(plan);
  }
  return out + "}";
}

// A map is YAML, or JSON that reads as a NavigationProblem with an environment.
bool is_navigation(const std::string& path) {
  const auto ext = fs::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") return true;
  gtamp::proto::NavigationProblem p;
  return google::protobuf::util::JsonStringToMessage(read_file(path), &p).ok() && p.has_environment();
}

// "</" would end the inline script early: "<\/" means the same in JSON strings and JS code.
std::string script_safe(std::string s) {
  for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3) s.replace(at, 2, "<\\/");
  return s;
}

struct ViewArgs {
  std::string problem, plan, output, viewer_js;
  bool predicates = false;
  double budget = 0;
  std::uint64_t seed = 1;
};

}  // namespace

void gtamp::cli::add_view_commands(CLI::App& app, CommandTable& commands) {
  auto args = std::make_shared<ViewArgs>();
  auto* view = app.add_subcommand(
      "view", "Write one self-contained HTML page that shows a problem or map and animates its plan");
  view->add_option("problem", args->problem, "problem JSON, or a navigation map (YAML or NavigationProblem JSON)")
      ->required();
  view->add_option("plan,--plan", args->plan, "plan JSON (manipulation or navigation)");
  view->add_option("-o,--output", args->output, "HTML file")->required();
  view->add_flag("--predicates", args->predicates, "colour objects by the predicate table and list it (manipulation)");
  view->add_option("--budget", args->budget, "time budget of the predicate table in s (default: the problem's)");
  view->add_option("--seed", args->seed, "seed of a random: map");
  view->add_option("--viewer-js", args->viewer_js, "viewer bundle to inline (default: gtamp-viewer.js next to gtamp)");
  commands.add(view, [args] {
    const std::string bundle = find_bundle(args->viewer_js);
    const bool nav = is_navigation(args->problem);
    const std::string data = nav ? navigation_data(args->problem, args->plan, args->seed)
                                 : manipulation_data(args->problem, args->plan, args->predicates, args->budget);
    std::ofstream out(args->output, std::ios::binary);
    if (!out) throw gtamp::InputError(args->output, "file", "cannot write");
    out << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>gtamp view</title></head><body>\n"
        << "<script id=\"gtamp-data\" type=\"application/json\">" << script_safe(data) << "</script>\n"
        << "<script>" << script_safe(bundle) << "</script>\n</body></html>\n";
    if (!out) throw gtamp::InputError(args->output, "file", "write failed");
    std::printf("wrote %s (%s, %.0f kB)\n", args->output.c_str(), nav ? "navigation" : "manipulation",
                static_cast<double>(out.tellp()) / 1024.0);
    return static_cast<int>(kOk);
  });
}
