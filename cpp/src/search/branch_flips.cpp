// The exact triple flips of a chain (branch_flips.hpp).
#include "search/branch_flips.hpp"

#include <cmath>
#include <random>

#include "search/error_target.hpp"
#include "search/search_run.hpp"

namespace directik::detail {

namespace {

/// Three fixed test configurations (columns): revolute joints uniform in [-pi, pi], the others at
/// the mid-limits (0 when a limit is infinite).
Eigen::MatrixXd test_configurations(const Robot& robot) {
  const int n = robot.dof();
  std::mt19937_64 rng(20261218);
  Eigen::MatrixXd q(n, 3);
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < n; ++i) {
      const double lo = robot.lower()[i], hi = robot.upper()[i];
      const bool revolute = robot.links()[static_cast<std::size_t>(i)].type == JointType::Revolute;
      q(i, c) = revolute ? M_PI * (2.0 * uniform01(rng) - 1.0) : std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
    }
  }
  return q;
}

/// Whether joints j, j + 1, j + 2 are revolute and their flip keeps the pose of every test
/// configuration to 1e-9 in R and p.
bool exact_flip(const Robot& robot, const Eigen::MatrixXd& q, int j) {
  for (int i = j; i < j + 3; ++i) {
    if (robot.links()[static_cast<std::size_t>(i)].type != JointType::Revolute) return false;
  }
  for (int c = 0; c < q.cols(); ++c) {
    Eigen::VectorXd m = q.col(c);
    m[j] += M_PI;
    m[j + 1] = -m[j + 1];
    m[j + 2] += M_PI;
    const Transform a = robot.fk(q.col(c)), b = robot.fk(m);
    if (!((a.R - b.R).cwiseAbs().maxCoeff() < 1e-9 && (a.p - b.p).cwiseAbs().maxCoeff() < 1e-9)) return false;
  }
  return true;
}

}  // namespace

BranchFlips::BranchFlips(const Robot& robot, bool find) {
  if (!find) return;
  const Eigen::MatrixXd q = test_configurations(robot);
  for (int j = 0; j + 2 < robot.dof() && count_ < kMaxFlips; ++j) {
    if (exact_flip(robot, q, j)) first_[count_++] = j;
  }
}

bool BranchFlips::image(const Robot& robot, const std::vector<char>& continuous, const Eigen::VectorXd& q,
                        unsigned mask, Eigen::VectorXd& out) const {
  out = q;
  for (int b = 0; b < count_; ++b) {
    if ((mask & (1u << b)) == 0) continue;
    const int j = first_[b];
    out[j] += M_PI;
    out[j + 1] = -out[j + 1];
    out[j + 2] += M_PI;
  }
  for (int i = 0; i < robot.dof(); ++i) {
    if (out[i] == q[i]) continue;
    if (continuous[static_cast<std::size_t>(i)]) {
      out[i] = wrap_angle(out[i]);
      continue;
    }
    const double lo = robot.lower()[i], hi = robot.upper()[i];
    double v = out[i];
    if (std::isfinite(lo)) v = lo + std::fmod(std::fmod(v - lo, 2.0 * M_PI) + 2.0 * M_PI, 2.0 * M_PI);
    if (!(v >= lo && v <= hi)) return false;
    out[i] = v;
  }
  return true;
}

}  // namespace directik::detail
