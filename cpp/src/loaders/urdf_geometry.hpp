#pragma once
// Private to the loaders: the collision part of the URDF loader (<collision> elements, STL
// meshes, SRDF disabled pairs). Robot::from_urdf (robot.hpp) documents the rules.

#include <tinyxml2.h>

#include <string>
#include <utility>
#include <vector>

#include "directik/collision.hpp"
#include "directik/transform.hpp"

namespace directik::detail {

/// Where mesh filenames are resolved and how messages name the source.
struct UrdfMeshContext {
  std::string where;     ///< "URDF 'path'" or "URDF text"
  std::string base_dir;  ///< folder of the URDF file ("" for URDF text: the current folder)
};

/// What reading one link's <collision> elements gave.
struct LinkCollisions {
  std::vector<Shape> shapes;  ///< in the frame T_frame_link maps the link into
  std::string problem;        ///< a mesh that could not be used ("" when none)
  bool used_stl = false;      ///< an STL mesh was replaced by its bounding shape
};

/// The <collision> shapes of URDF link `link`, moved by T_frame_link (the link frame's pose in the
/// body frame they go to), appended to out.
/// @throws InvalidArgument naming the link on malformed or invalid primitive geometry
void read_link_collisions(const tinyxml2::XMLElement* link, const Transform& T_frame_link,
                          const UrdfMeshContext& context, LinkCollisions& out);

/// The (link1, link2) pairs of an SRDF's <disable_collisions> elements.
/// @param path_or_xml  a file path, or the SRDF text (first non-blank character '<')
/// @throws InvalidArgument on an unreadable file, malformed XML, entity declarations, or a
///         <disable_collisions> without link1 and link2
std::vector<std::pair<std::string, std::string>> read_srdf_disabled(const std::string& path_or_xml);

/// The vertices of an STL file (binary or ASCII), as read.
/// @throws InvalidArgument (what names the file) on malformed STL or no triangles
std::vector<Vector3> read_stl_vertices(const std::string& bytes, const std::string& what);

}  // namespace directik::detail
