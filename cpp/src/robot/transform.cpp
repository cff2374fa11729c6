#include "directik/transform.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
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

namespace {

void check_last_row(const Matrix4& M, const char* what, double tol) {
  const Eigen::RowVector4d last = M.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tol) {
    std::ostringstream msg;
    msg << what << ": expected last row [0 0 0 1], got [" << last << "]";
    throw InvalidArgument(msg.str());
  }
}

void check_proper(double det, const char* what) {
  if (!(det > 0.0)) {
    std::ostringstream msg;
    msg << what << ": expected a proper rotation (det = +1), got det = " << det;
    throw InvalidArgument(msg.str());
  }
}

}  // namespace

Transform Transform::from_matrix(const Matrix4& M, const char* what, double tol) {
  detail::check_finite(what, M.data(), 16);
  check_last_row(M, what, tol);
  const Matrix3 R = M.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  if (ortho > tol) {
    std::ostringstream msg;
    msg << what << ": expected an orthonormal rotation block (|R^T R - I| <= " << tol << "), got deviation "
        << ortho << "; directik.orthonormalize(T) (C++: directik::orthonormalize) gives the nearest rigid transform";
    throw InvalidArgument(msg.str());
  }
  const double det = R.determinant();
  check_proper(det, what);  // within tol of orthonormal, det is near +1 or near -1
  Transform T;
  // Round-off-level blocks stay bit-for-bit as given; float32-level ones are projected so that
  // the search, whose tolerances go down to 1e-12, aims at a true rotation.
  T.R = ortho <= 1e-14 ? R : nearest_rotation(R, what);
  T.p = M.topRightCorner<3, 1>();
  return T;
}

Matrix3 nearest_rotation(const Matrix3& M, const char* what) {
  detail::check_finite(what, M.data(), 9);
  check_proper(M.determinant(), what);
  const Eigen::JacobiSVD<Matrix3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // det M > 0 makes det(U V^T) = +1: U V^T is a rotation, the nearest one.
  return svd.matrixU() * svd.matrixV().transpose();
}

Transform orthonormalize(const Matrix4& M, const char* what) {
  detail::check_finite(what, M.data(), 16);
  check_last_row(M, what, kRotationTolerance);
  Transform T;
  T.R = nearest_rotation(M.topLeftCorner<3, 3>(), what);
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
