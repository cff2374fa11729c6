#pragma once
/// @file dh.hpp
/// Denavit–Hartenberg loaders into the one Robot form.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "directik/robot.hpp"

namespace directik {

/// One DH row. For Craig's modified DH (`DHConvention::Modified`), row i holds
/// a_{i-1}, alpha_{i-1}, d_i, theta_offset_i and A_i = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
/// For standard (distal) DH (`DHConvention::Standard`), row i holds a_i, alpha_i, d_i,
/// theta_offset_i and A_i = RotZ(theta) TransZ(d) TransX(a) RotX(alpha).
/// Revolute: theta = q + theta_offset; prismatic: d_i = q + d.
struct DHRow {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta_offset = 0.0;
  JointType type = JointType::Revolute;
};

/// Which DH convention the rows follow.
enum class DHConvention { Modified, Standard };

/// Converts DH rows into robot links. For the standard convention the trailing
/// TransX(a_n) RotX(alpha_n) of the last row cannot live in a link and is returned in
/// `tail` (to be pre-multiplied onto the tool); for the modified convention tail is identity.
/// @throws InvalidArgument on an empty table or non-finite values.
std::vector<Link> links_from_dh(const std::vector<DHRow>& rows, DHConvention convention, Transform& tail);

/// Re-expresses link inertias given in the DH convention's link frames (standard DH: distal
/// frame i) in the robot's link frames (frame after joint i's motion); identity for modified DH.
/// @throws InvalidArgument when inertias and rows differ in number.
void inertias_to_link_frames(const std::vector<DHRow>& rows, DHConvention convention, std::vector<Inertia>& inertias);

namespace detail {
/// Robot from a DH table in either convention (Robot::from_modified_dh / from_standard_dh).
Robot robot_from_dh(const std::vector<DHRow>& rows, DHConvention convention, Eigen::VectorXd lower,
                    Eigen::VectorXd upper, Transform base, Transform tool, Vector3 gravity,
                    std::optional<std::vector<Inertia>> inertias, std::string name);
}  // namespace detail

}  // namespace directik
