#pragma once
/// Finding the files a URDF names the way ROS users expect: package://NAME/... through a
/// package search path, file://, and paths relative to the URDF.
#include <map>
#include <string>
#include <vector>

#include "gtamp/kinematics/robot_model.hpp"

namespace gtamp {

/// The folders of GTAMP_PACKAGE_PATH (colon-separated, like ROS_PACKAGE_PATH), in order.
std::vector<std::string> package_path_from_env();

/// The file that `uri` names. `package://NAME/REST` is REST inside package NAME: a folder
/// NAME directly in a search folder, a search folder itself named NAME, or a folder NAME
/// holding a package.xml up to three levels below a search folder (first match in search
/// order). `file:///abs` is that path; anything else is a path, relative to `relative_to`
/// when not absolute. Throws InputError naming the URI and the folders searched when no
/// file is there.
std::string resolve_resource(const std::string& uri, const std::string& relative_to,
                             const std::vector<std::string>& package_path);

/// Reads the files a URDF in folder `urdf_dir` names, through resolve_resource(). Files over
/// Mesh::kMaxFileBytes are refused before they are read.
ResourceReader file_reader(const std::string& urdf_dir, std::vector<std::string> package_path);

/// Serves files from `files` (URI as written -> contents), as a client inlined them.
ResourceReader inline_reader(std::map<std::string, std::string> files);

/// The mesh URIs of a URDF's <collision> elements, as written (the files a model reads).
/// Throws InputError (file `name`) when the URDF does not parse.
std::vector<std::string> collision_mesh_uris(const std::string& urdf_xml, const std::string& name);

/// Wraps `reader` so that every file read is also kept in `record` (URI -> contents).
ResourceReader recording_reader(ResourceReader reader, std::map<std::string, std::string>& record);

}  // namespace gtamp
