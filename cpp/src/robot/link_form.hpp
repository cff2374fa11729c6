#pragma once
/// @file robot/link_form.hpp
/// Internal: the cached DH form of a link's fixed transform (not part of the API).

namespace directik::detail {

/// Private cached form of one link's fixed transform, derived once by the Robot constructor.
/// links() stays the one representation; this is only a faster way to apply it. When the fixed
/// transform has the DH structure RotX(alpha) TransX(a) RotZ(theta0) TransZ(d) (within 1e-15:
/// every modified- and standard-DH link, and URDF joints whose axes line up that way), the
/// kinematics compose it from these six numbers without the zero terms of a general product;
/// otherwise (dh == false) they use Link::fixed as a general rigid transform.
struct LinkForm {
  bool dh = false;
  double cos_alpha = 1.0, sin_alpha = 0.0;    ///< RotX(alpha)
  double cos_theta0 = 1.0, sin_theta0 = 0.0;  ///< RotZ(theta0), the joint offset
  double a = 0.0, d = 0.0;                    ///< TransX(a), TransZ(d) (m)
};

/// The kinematics and dynamics kernels' access to a Robot's cached forms
/// (robot/kinematics_kernels.hpp defines it).
struct RobotAccess;

}  // namespace directik::detail
