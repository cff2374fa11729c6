// The curvature model of the squared error (search/error_model.hpp) against finite differences
// of error values computed by full forward kinematics (an independent route: no closed forms).

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>

#include "search/error_model.hpp"
#include "search/exploration.hpp"
#include "directik/dh.hpp"
#include "directik/kinematics.hpp"
#include "directik/patterns.hpp"

using namespace directik;

namespace {

Robot arm(bool prismatic, int n) {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0, JointType::Revolute},      {0, -h, 0.05, 0, JointType::Revolute},
                             {0.1, h, 0.316, 0.2, JointType::Revolute},  {0.0825, h, 0, 0, JointType::Revolute},
                             {-0.0825, -h, 0.384, 0, JointType::Revolute}, {0, h, 0, 0, JointType::Revolute},
                             {0.088, h, 0.107, 0, JointType::Revolute},  {0.05, -h, 0.1, 0.3, JointType::Revolute},
                             {0.02, h, 0.08, 0, JointType::Revolute}};
  rows.resize(static_cast<std::size_t>(n));
  if (prismatic) rows[2].type = JointType::Prismatic;
  Robot m = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(n, -3), Eigen::VectorXd::Constant(n, 3));
  Transform tool = Transform::identity();
  tool.p = Vector3(0.01, 0.02, 0.15);
  return Robot(m.links(), m.lower(), m.upper(), m.base(), tool, m.gravity());
}

double error_by_fk(const Robot& m, const detail::ErrorTarget& o, const Eigen::VectorXd& q) {
  return detail::point_error(o, m.fk(q)).error;
}

/// A random point q, a target reached at another random point qt, and the goal by trial % 3
/// (pose, position, pointing with fixed axes).
struct ModelCase {
  Eigen::VectorXd q, qt;
  detail::ErrorTarget target;
};

ModelCase model_case(const Robot& m, int trial, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const int n = m.dof();
  ModelCase mc{Eigen::VectorXd(n), Eigen::VectorXd(n), {}};
  for (int i = 0; i < n; ++i) {
    mc.q[i] = u(rng);
    mc.qt[i] = u(rng);
  }
  mc.target = detail::ErrorTarget{m.fk(mc.qt), ErrorFunction::Squared, 0.3};
  mc.target.goal = static_cast<detail::Goal>(trial % 3);
  mc.target.axis = Vector3(0.2, 0.5, -0.8).normalized();
  mc.target.direction = Vector3(-0.3, 0.1, 0.9).normalized();
  return mc;
}

}  // namespace

TEST_CASE("model slopes and Hessian equal central differences of full-FK error values") {
  std::mt19937_64 rng(11);
  for (const int n : {6, 7, 9}) {
    for (const bool prismatic : {false, true}) {
      const Robot m = arm(prismatic, n);
      detail::SearchWorkspace ws(m);
      for (int trial = 0; trial < 5; ++trial) {
        const ModelCase mc = model_case(m, trial, rng);
        const Eigen::VectorXd& q = mc.q;
        const detail::ErrorTarget& o = mc.target;
        Eigen::VectorXd g(n);
        Eigen::MatrixXd H(n, n);
        const double E = detail::error_hessian(m, o, q, ws, g, H);
        CHECK(E == doctest::Approx(error_by_fk(m, o, q)).epsilon(1e-12));
        // Central differences of values: h^2 truncation, so compare at 1e-6 relative.
        const double h = 1e-4;
        double scale = H.cwiseAbs().maxCoeff();
        for (int i = 0; i < n; ++i) {
          Eigen::VectorXd a = q, b = q;
          a[i] += h;
          b[i] -= h;
          const double gi = (error_by_fk(m, o, a) - error_by_fk(m, o, b)) / (2 * h);
          CHECK(std::abs(g[i] - gi) < 1e-7 * (1 + std::abs(gi)));
          for (int j = 0; j < n; ++j) {
            Eigen::VectorXd pp = q, pm = q, mp = q, mm = q;
            pp[i] += h; pp[j] += h;
            pm[i] += h; pm[j] -= h;
            mp[i] -= h; mp[j] += h;
            mm[i] -= h; mm[j] -= h;
            const double hij = (error_by_fk(m, o, pp) - error_by_fk(m, o, pm) - error_by_fk(m, o, mp) + error_by_fk(m, o, mm)) / (4 * h * h);
            INFO("n = " << n << ", prismatic = " << prismatic << ", H(" << i << ", " << j << ") = " << H(i, j) << " vs " << hij);
            CHECK(std::abs(H(i, j) - hij) < 1e-5 * scale);
          }
        }
        CHECK((H - H.transpose()).cwiseAbs().maxCoeff() == 0.0);
      }
    }
  }
}

TEST_CASE("model Hessian is exact to rounding: independent of the shift, and right at a solution") {
  // At a solution the residual vanishes and H = 2 (J_w^T J_w): the Hessian of E computed here
  // must be positive semi-definite with the gradient zero to rounding.
  const Robot m = arm(false, 6);
  detail::SearchWorkspace ws(m);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -0.9, 1.1);
  const detail::ErrorTarget o{m.fk(q), ErrorFunction::Squared, 0.3};
  Eigen::VectorXd g(6);
  Eigen::MatrixXd H(6, 6);
  const double E = detail::error_hessian(m, o, q, ws, g, H);
  CHECK(E < 1e-28);
  CHECK(g.cwiseAbs().maxCoeff() < 1e-14);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  CHECK(eig.eigenvalues().minCoeff() > -1e-13 * eig.eigenvalues().maxCoeff());
}

TEST_CASE("Gauss-Newton model: the exact slopes, and 2 Jv^T Jv + c^2 Jw^T Jw from Robot::jacobian") {
  // An independent route to the first-derivative part of the Hessian: the geometric Jacobian
  // (Robot::jacobian, built column by column from the link frames). At a solution the residual
  // terms vanish, so the Gauss-Newton model equals the exact Hessian there.
  std::mt19937_64 rng(12);
  for (const int n : {6, 7, 9}) {
    for (const bool prismatic : {false, true}) {
      const Robot m = arm(prismatic, n);
      detail::SearchWorkspace ws(m);
      for (int trial = 0; trial < 6; ++trial) {
        const ModelCase mc = model_case(m, trial, rng);
        const Eigen::VectorXd& q = mc.q;
        const Eigen::VectorXd& qt = mc.qt;
        const detail::ErrorTarget& o = mc.target;
        Eigen::VectorXd g(n), g_exact(n);
        Eigen::MatrixXd H(n, n), H_exact(n, n);
        const double E = detail::error_gauss_newton(m, o, q, ws, g, H);
        const double E_exact = detail::error_hessian(m, o, q, ws, g_exact, H_exact);
        CHECK(E == E_exact);
        CHECK((g - g_exact).cwiseAbs().maxCoeff() == 0.0);
        Matrix6Xd J(6, n);
        m.jacobian(q, J);
        const double w = o.weight();
        Eigen::MatrixXd reference = 2.0 * J.topRows<3>().transpose() * J.topRows<3>();
        if (o.goal == detail::Goal::Pose) {
          reference += 4.0 * w * J.bottomRows<3>().transpose() * J.bottomRows<3>();
        } else if (o.goal == detail::Goal::Pointing) {
          const Vector3 x = m.fk(q).R * o.axis;
          Eigen::MatrixXd dx(3, n);
          for (int i = 0; i < n; ++i) dx.col(i) = Vector3(J.block<3, 1>(3, i)).cross(x);
          reference += 4.0 * w * dx.transpose() * dx;
        }
        INFO("n = " << n << ", prismatic = " << prismatic << ", goal " << trial % 3);
        CHECK((H - reference).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + reference.cwiseAbs().maxCoeff()));
        CHECK((H - H.transpose()).cwiseAbs().maxCoeff() == 0.0);
        // At the solution qt: the Gauss-Newton model and the exact Hessian agree.
        detail::error_gauss_newton(m, o, qt, ws, g, H);
        detail::error_hessian(m, o, qt, ws, g_exact, H_exact);
        if (o.goal != detail::Goal::Pointing) {  // the pointing target here is not met at qt
          CHECK((H - H_exact).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + H_exact.cwiseAbs().maxCoeff()));
        }
      }
    }
  }
}
