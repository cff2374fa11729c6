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

Model model_from_dh(const std::vector<DHRow>& rows, DHConvention convention, Eigen::VectorXd lower,
                    Eigen::VectorXd upper, Transform base, Transform tool, Vector3 gravity,
                    std::optional<std::vector<Inertia>> inertias, std::string name) {
  Transform tail;
  std::vector<Link> links = links_from_dh(rows, convention, tail);
  if (inertias && convention == DHConvention::Standard) {
    // Standard-DH inertias are given in distal frame i = model frame i * tail_i; the model
    // keeps them in its own link frames, so move them over.
    std::vector<Transform> tails(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      tails[i] = Transform::translation(rows[i].a, 0, 0) * Transform::rot_x(rows[i].alpha);
    }
    if (inertias->size() == rows.size()) {
      for (std::size_t i = 0; i < rows.size(); ++i) {
        Inertia& I = (*inertias)[i];
        I.com = tails[i].R * I.com + tails[i].p;
        I.inertia_com = tails[i].R * I.inertia_com * tails[i].R.transpose();
      }
    }
  }
  return Model(std::move(links), std::move(lower), std::move(upper), base, tail * tool, gravity,
               std::move(inertias), std::move(name));
}

}  // namespace directik
