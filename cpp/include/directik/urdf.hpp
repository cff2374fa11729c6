#pragma once
/// @file urdf.hpp
/// URDF loader: the serial chain between two links of a URDF, in the one Robot form.
///
/// Each moving joint (revolute, continuous, prismatic) becomes one Link whose fixed transform is
/// (everything since the previous moving joint) · origin · R_axis, where R_axis turns local z
/// onto the joint axis (any non-zero axis, normalised), so the joint moves about/along z as the
/// model requires. Fixed joints fold into the neighbouring transforms, and the inertials of the
/// links they attach merge (parallel-axis theorem) into the moving body they ride on; what
/// follows the last moving joint becomes the tool transform. Limits: continuous joints, and
/// revolute/prismatic joints without <limit>, are unlimited; a missing lower/upper attribute is
/// 0 (the URDF default).
///
/// Refused with InvalidArgument, the message naming the file (or "URDF text"), the joint and the
/// expected and actual value: malformed XML; a document that declares entities (<!ENTITY>: no
/// entity expansion, no external entities) or an external DTD; xacro input (<xacro:...> elements or
/// ${...} / $(...) substitutions; expand it first:
/// `xacro robot.urdf.xacro > robot.urdf`); a missing link (the message lists the links); two
/// parents for one link or a cycle; no serial chain from base_link down to tip_link; floating or
/// planar joints; <mimic> joints in the chain (coupled joints are not part of the model: one
/// independent coordinate per joint); malformed numbers or a zero axis; a <robot>, <link> or
/// <joint> whose name is not valid UTF-8 (anywhere in the file, on the chain or not).
///
/// Warnings (appended to *warnings when given, never thrown): a moving joint with lower == upper
/// (kept as a joint that its limits hold still, so q keeps one entry per URDF joint), and link
/// inertias unusable for dynamics (see detail::inertia_problem: the model still loads for
/// kinematics and IK; its dynamics throw MissingData naming the link). A URDF link with a
/// negative mass makes the body it merges into unusable (its Inertia keeps that mass), whatever
/// positive masses it is merged with.
///
/// The parser is TinyXML-2 (no DTD processing at all; the loader refuses DTD declarations
/// before parsing, so neither entity expansion nor external entities can happen). urdfdom (the
/// ROS parser) was not used: its parseURDF returns null and reports why only through
/// console_bridge's log, so no message could name the joint or list the links; it requires
/// <limit> on revolute joints and a single-rooted tree of the whole file (visuals, materials
/// included), which refuses chains of files whose other parts it dislikes; Debian's 3.0 builds on
/// the unmaintained TinyXML 1 (in its public header) and exports absolute library paths rather
/// than targets. What the loader needs (joints, origins, axes, limits, mimic, inertials) is a
/// small part of the format.

#include <string>
#include <vector>

#include "directik/robot.hpp"

namespace directik {

/// Loads the chain base_link -> tip_link of a URDF.
/// @param path_or_xml  a file path, or the URDF XML text itself (a string whose first non-blank
///                     character is '<')
/// @param base_link    the chain's first link: its frame is the model's base (world) frame
/// @param tip_link     the chain's last link: its frame is the flange
/// @param warnings     when not null, receives one message per warning (see above)
/// @throws InvalidArgument as described above
Robot load_urdf(const std::string& path_or_xml, const std::string& base_link, const std::string& tip_link,
                std::vector<std::string>* warnings = nullptr);

}  // namespace directik
