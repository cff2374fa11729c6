#include "directik/transform.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "directik/error.hpp"

namespace directik {

Transform Transform::rot_x(double angle) {
  Transform T;
  const double c = std::cos(angle), s = std::sin(angle);
  T.R << 1, 0, 0, 0, c, -s, 0, s, c;
  return T;
}

Transform Transform::rot_z(double angle) {
  Transform T;
  const double c = std::cos(angle), s = std::sin(angle);
  T.R << c, -s, 0, s, c, 0, 0, 0, 1;
  return T;
}

Transform Transform::translation(double x, double y, double z) {
  Transform T;
  T.p = Vector3(x, y, z);
  return T;
}

Transform Transform::from_matrix(const Matrix4& M, const char* what, double tol) {
  detail::check_finite(what, M.data(), 16);
  const Eigen::RowVector4d last = M.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tol) {
    std::ostringstream msg;
    msg << what << ": expected last row [0 0 0 1], got [" << last << "]";
    throw InvalidArgument(msg.str());
  }
  const Matrix3 R = M.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  if (ortho > tol) {
    std::ostringstream msg;
    msg << what << ": expected an orthonormal rotation block (|R^T R - I| <= " << tol << "), got deviation "
        << ortho;
    throw InvalidArgument(msg.str());
  }
  const double det = R.determinant();
  if (std::abs(det - 1.0) > tol) {
    std::ostringstream msg;
    msg << what << ": expected a proper rotation (det = +1), got det = " << det;
    throw InvalidArgument(msg.str());
  }
  Transform T;
  T.R = R;
  T.p = M.topRightCorner<3, 1>();
  return T;
}

Matrix4 Transform::matrix() const {
  Matrix4 M = Matrix4::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = p;
  return M;
}

}  // namespace directik
