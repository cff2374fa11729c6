#include "directik/dh.hpp"

#include "directik/error.hpp"

namespace directik {

std::vector<Link> links_from_dh(const std::vector<DHRow>& rows, DHConvention convention, Transform& tail) {
  if (rows.empty()) {
    throw InvalidArgument("DH table: expected at least 1 row, got 0");
  }
  std::vector<Link> links;
  links.reserve(rows.size());
  // All z-axis motions commute, so RotZ(offset) TransZ(d) can sit before the joint motion
  // for either joint type: fixed_i = X_{i-1} RotZ(offset_i) TransZ(d_i).
  Transform carry = Transform::identity();  // standard DH: TransX(a_{i-1}) RotX(alpha_{i-1})
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DHRow& r = rows[i];
    const double v[4] = {r.a, r.alpha, r.d, r.theta_offset};
    detail::check_finite(("DH row " + std::to_string(i + 1)).c_str(), v, 4);
    const Transform zpart = Transform::rot_z(r.theta_offset) * Transform::translation(0, 0, r.d);
    Link link;
    link.type = r.type;
    if (convention == DHConvention::Modified) {
      link.fixed = Transform::rot_x(r.alpha) * Transform::translation(r.a, 0, 0) * zpart;
    } else {
      link.fixed = carry * zpart;
      carry = Transform::translation(r.a, 0, 0) * Transform::rot_x(r.alpha);
    }
    links.push_back(link);
  }
  tail = carry;
  return links;
}

void inertias_to_link_frames(const std::vector<DHRow>& rows, DHConvention convention,
                             std::vector<Inertia>& inertias) {
  detail::check_size("inertias", static_cast<long>(rows.size()), static_cast<long>(inertias.size()));
  if (convention == DHConvention::Modified) return;  // Craig's frame i is the robot's link frame i
  // Standard-DH frame i = link frame i * TransX(a_i) RotX(alpha_i): move each inertia over.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Transform X = Transform::translation(rows[i].a, 0, 0) * Transform::rot_x(rows[i].alpha);
    Inertia& I = inertias[i];
    I.com = X.R * I.com + X.p;
    I.inertia_com = X.R * I.inertia_com * X.R.transpose();
  }
}

Robot detail::robot_from_dh(const std::vector<DHRow>& rows, DHConvention convention, Eigen::VectorXd lower,
                            Eigen::VectorXd upper, Transform base, Transform tool, Vector3 gravity,
                            std::optional<std::vector<Inertia>> inertias, std::string name) {
  Transform tail;
  std::vector<Link> links = links_from_dh(rows, convention, tail);
  if (inertias) inertias_to_link_frames(rows, convention, *inertias);
  return Robot(std::move(links), std::move(lower), std::move(upper), base, tail * tool, gravity,
               std::move(inertias), std::move(name));
}

Robot Robot::from_modified_dh(const std::vector<DHRow>& rows, Eigen::VectorXd lower, Eigen::VectorXd upper,
                              Transform base, Transform tool, Vector3 gravity,
                              std::optional<std::vector<Inertia>> inertias, std::string name) {
  return detail::robot_from_dh(rows, DHConvention::Modified, std::move(lower), std::move(upper), base, tool, gravity,
                               std::move(inertias), std::move(name));
}

Robot Robot::from_standard_dh(const std::vector<DHRow>& rows, Eigen::VectorXd lower, Eigen::VectorXd upper,
                              Transform base, Transform tool, Vector3 gravity,
                              std::optional<std::vector<Inertia>> inertias, std::string name) {
  return detail::robot_from_dh(rows, DHConvention::Standard, std::move(lower), std::move(upper), base, tool, gravity,
                               std::move(inertias), std::move(name));
}

}  // namespace directik
