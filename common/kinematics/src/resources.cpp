#include "gtamp/kinematics/resources.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/core/mesh.hpp"

namespace gtamp {
namespace fs = std::filesystem;

namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// The folder of package `name` under `root`, or empty.
fs::path find_package(const fs::path& root, const std::string& name) {
  std::error_code ec;
  if (fs::is_directory(root / name, ec)) return root / name;
  if (root.filename() == name && fs::is_directory(root, ec)) return root;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    if (it.depth() >= 3) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_directory(ec) && it->path().filename() == name && fs::exists(it->path() / "package.xml", ec))
      return it->path();
  }
  return {};
}

std::string joined(const std::vector<std::string>& folders) {
  if (folders.empty()) return "none (set GTAMP_PACKAGE_PATH or the problem's package_path)";
  std::string out;
  for (const auto& f : folders) out += (out.empty() ? "" : ", ") + f;
  return out;
}

}  // namespace

std::vector<std::string> package_path_from_env() {
  std::vector<std::string> folders;
  const char* value = std::getenv("GTAMP_PACKAGE_PATH");
  if (!value) return folders;
  std::stringstream in(value);
  std::string folder;
  while (std::getline(in, folder, ':'))
    if (!folder.empty()) folders.push_back(folder);
  return folders;
}

std::string resolve_resource(const std::string& uri, const std::string& relative_to,
                             const std::vector<std::string>& package_path) {
  std::error_code ec;
  if (starts_with(uri, "package://")) {
    const std::string rest = uri.substr(10);
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0)
      throw InputError(uri, "", "a package:// URI needs a package name and a path: package://NAME/PATH");
    const std::string name = rest.substr(0, slash), path = rest.substr(slash + 1);
    for (const auto& folder : package_path) {
      const fs::path package = find_package(folder, name);
      if (package.empty()) continue;
      if (fs::is_regular_file(package / path, ec)) return (package / path).string();
      throw InputError(uri, "",
                       "package '" + name + "' is " + package.string() + ", but it has no file '" + path + "'");
    }
    throw InputError(uri, "", "no package '" + name + "' in the package path; searched: " + joined(package_path));
  }
  fs::path path = starts_with(uri, "file://") ? fs::path(uri.substr(7)) : fs::path(uri);
  if (path.empty()) throw InputError(uri, "", "empty file name");
  if (path.is_relative()) path = fs::path(relative_to) / path;
  if (!fs::is_regular_file(path, ec)) throw InputError(uri, "", "no file " + path.string());
  return path.string();
}

ResourceReader file_reader(const std::string& urdf_dir, std::vector<std::string> package_path) {
  return [urdf_dir, package_path = std::move(package_path)](const std::string& uri) {
    const std::string path = resolve_resource(uri, urdf_dir, package_path);
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (!ec && size > Mesh::kMaxFileBytes)
      throw InputError(path, "",
                       "the file has " + std::to_string(size >> 20) + " MB; at most " +
                           std::to_string(Mesh::kMaxFileBytes >> 20) + " MB are accepted (decimate the mesh)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  };
}

ResourceReader inline_reader(std::map<std::string, std::string> files) {
  auto shared = std::make_shared<const std::map<std::string, std::string>>(std::move(files));
  return [shared](const std::string& uri) {
    const auto it = shared->find(uri);
    if (it == shared->end())
      throw InputError(uri, "",
                       "the submission carries no file for this URI (the client sends the files a URDF names)");
    return it->second;
  };
}

std::vector<std::string> collision_mesh_uris(const std::string& urdf_xml, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(urdf_xml.c_str(), urdf_xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(name, "", std::string("URDF does not parse: ") + (doc.ErrorStr() ? doc.ErrorStr() : ""));
  std::vector<std::string> uris;
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  for (auto* link = robot ? robot->FirstChildElement("link") : nullptr; link; link = link->NextSiblingElement("link"))
    for (auto* c = link->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const auto* geometry = c->FirstChildElement("geometry");
      const auto* mesh = geometry ? geometry->FirstChildElement("mesh") : nullptr;
      const char* file = mesh ? mesh->Attribute("filename") : nullptr;
      if (file && std::find(uris.begin(), uris.end(), file) == uris.end()) uris.emplace_back(file);
    }
  return uris;
}

ResourceReader recording_reader(ResourceReader reader, std::map<std::string, std::string>& record) {
  return [reader = std::move(reader), &record](const std::string& uri) {
    std::string data = reader(uri);
    record[uri] = data;
    return data;
  };
}

}  // namespace gtamp
