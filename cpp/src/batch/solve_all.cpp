// solve_all_classes: the search loop of directik.solve_all (the method: python/directik/solve_all.py).
// Every buffer is sized before the first start; a new class may grow `classes` (rare: a
// handful per call), nothing else allocates inside the loop.

#include "directik/solve_all.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "directik/error.hpp"
#include "directik/search.hpp"

namespace directik {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr long kMaxClasses = 100000;

double wrap(double x) {
  double r = std::fmod(x + kPi, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r - kPi;
}

/// v within [lo, hi]: moved by whole turns first on a revolute joint, then clamped.
double into_box(double v, double lo, double hi, bool revolute) {
  if (revolute && v < lo) v += kTwoPi * std::ceil((lo - v) / kTwoPi);
  if (revolute && v > hi) v -= kTwoPi * std::ceil((v - hi) / kTwoPi);
  return std::min(std::max(v, lo), hi);
}

/// The largest component of the pose error: position (m) and the rotation vector of
/// R_target^T R (rad), as directik.protocol.pose_error computes it.
double largest_pose_error(const Transform& target, const Transform& T) {
  const Matrix3 R = target.R.transpose() * T.R;
  const Vector3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double s = 0.5 * w.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  const double scale = s > 1e-12 ? 0.5 * std::atan2(s, c) / s : 0.5;
  return std::max((T.p - target.p).cwiseAbs().maxCoeff(), (w * scale).cwiseAbs().maxCoeff());
}

/// Every component of the pose error below tol (NaN is not).
bool pose_within(const Transform& target, const Transform& T, double tol) { return largest_pose_error(target, T) < tol; }

/// Deterministic uniform doubles in [0, 1) and bounded integers from mt19937_64 (whose output
/// the standard fixes), not from the library's distributions (whose algorithms it does not).
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  int below(int k) { return static_cast<int>(g_() % static_cast<std::uint64_t>(k)); }

 private:
  std::mt19937_64 g_;
};

class ClassSearch {
 public:
  ClassSearch(const Robot& free, const Transform& target, const SolveAllSettings& s, double tolerance)
      : free_(free), target_(target), s_(s), tol_(tolerance), n_(free.dof()), revolute_(n_), image_(n_) {
    for (int j = 0; j < n_; ++j) revolute_[j] = free.links()[static_cast<std::size_t>(j)].type == JointType::Revolute ? 1.0 : 0.0;
    out_.classes.resize(std::max(16, s.count_bound), n_);
    out_.orbit.reserve(static_cast<std::size_t>(out_.classes.rows()));
    out_.hits.reserve(static_cast<std::size_t>(out_.classes.rows()));
    flip_starts_.resize(std::max<long>(1, static_cast<long>(s.flips.size()) * out_.classes.rows()), n_);
  }

  /// One start's result: counted, matched to a class or added (polished, with its map images).
  /// Only `random` starts (the seed's and the Latin-hypercube ones) count as draws for the
  /// Good–Turing estimate: a flip start aims at a branch, it is no random draw of a basin.
  /// Returns true when it added a class.
  bool add(const SolveResult& r, Solver& polisher, SolveResult& polished, bool random) {
    ++out_.starts;
    draws_ += random ? 1 : 0;
    const long hit = random ? 1 : 0;
    if (!r.success || !verified(r.q)) return false;
    canonical(r.q, image_);
    const int c = match(image_);
    if (c >= 0) {
      out_.hits[static_cast<std::size_t>(out_.orbit[static_cast<std::size_t>(c)])] += hit;
      return false;
    }
    polisher.solve(target_, r.q, polished);  // from the result itself: within the limits of the robot searched
    Eigen::VectorXd& q = polished.q;
    for (int j = 0; j < n_; ++j)
      if (revolute_[j] != 0.0) q[j] = wrap(q[j]);
    if (!verified(q)) q = image_;  // the unpolished row (verified above), same size: no allocation
    const int polished_class = match(q);  // a loose result may polish into a class already found
    if (polished_class >= 0) {
      out_.hits[static_cast<std::size_t>(out_.orbit[static_cast<std::size_t>(polished_class)])] += hit;
      return false;
    }
    const int orbit = static_cast<int>(out_.hits.size());
    out_.hits.push_back(hit);
    insert(q, orbit);
    queue_flips(q);
    for (const SolutionMap& m : s_.maps) {
      image_ = m.sign.cwiseProduct(q) + m.shift;
      for (int j = 0; j < n_; ++j)
        if (revolute_[j] != 0.0) image_[j] = wrap(image_[j]);
      if (verified(image_) && match(image_) < 0) insert(image_, orbit);
    }
    return true;
  }

  /// The next queued flip start, if any (copied to `out`).
  bool next_flip(Eigen::VectorXd& out) {
    if (flip_head_ == flip_count_) return false;
    out = flip_starts_.row(flip_head_++).transpose();
    return true;
  }

  long count() const { return count_; }
  long starts() const { return out_.starts; }

  /// stop="estimate": the count bound reached, or the Good–Turing estimate of the chance that
  /// a random start finds a new orbit, f1 / N (N random starts, f1 orbits hit by exactly one of
  /// them), at most 1 / (4 (orbits + 1)) after min_draws random starts.
  bool estimate_says_stop(long min_draws) const {
    if (s_.count_bound > 0 && count_ >= s_.count_bound) return true;
    if (draws_ < min_draws) return false;
    long f1 = 0;
    for (long h : out_.hits) f1 += h == 1;
    return 4.0 * static_cast<double>(f1) * static_cast<double>(out_.hits.size() + 1) <= static_cast<double>(draws_);
  }

  SolveAllClasses finish(bool timed_out, bool stopped) {
    out_.classes.conservativeResize(count_, n_);
    out_.timed_out = timed_out;
    out_.stopped = stopped;
    return std::move(out_);
  }

 private:
  bool verified(const Eigen::VectorXd& q) const {
    if (!q.allFinite()) return false;
    return pose_within(target_, free_.fk(q), tol_);
  }

  void canonical(const Eigen::VectorXd& q, Eigen::VectorXd& out) const {
    for (int j = 0; j < n_; ++j) out[j] = revolute_[j] != 0.0 ? wrap(q[j]) : q[j];
  }

  int match(const Eigen::VectorXd& q) const {
    for (long c = 0; c < count_; ++c) {
      bool same = true;
      for (int j = 0; j < n_ && same; ++j) {
        const double d = q[j] - out_.classes(c, j);
        same = std::abs(revolute_[j] != 0.0 ? wrap(d) : d) <= s_.separation;
      }
      if (same) return static_cast<int>(c);
    }
    return -1;
  }

  void queue_flips(const Eigen::VectorXd& q) {
    const long need = flip_count_ + static_cast<long>(s_.flips.size());
    if (need > flip_starts_.rows()) flip_starts_.conservativeResize(std::max(2 * flip_starts_.rows(), need), n_);
    for (const SolutionMap& f : s_.flips) {
      for (int j = 0; j < n_; ++j) {
        const double v = f.sign[j] * q[j] + f.shift[j];
        // Within the start box: one turn of a continuous joint, the limits of the others.
        flip_starts_(flip_count_, j) = into_box(v, s_.start_lo[j], s_.start_hi[j], revolute_[j] != 0.0);
      }
      ++flip_count_;
    }
  }

  void insert(const Eigen::VectorXd& q, int orbit) {
    if (count_ == out_.classes.rows()) out_.classes.conservativeResize(2 * count_, n_);
    out_.classes.row(count_++) = q.transpose();
    out_.orbit.push_back(orbit);
  }

  const Robot& free_;
  const Transform& target_;
  const SolveAllSettings& s_;
  double tol_;
  int n_;
  Eigen::VectorXd revolute_;  // 1 for a revolute joint
  Eigen::VectorXd image_;
  long count_ = 0;
  long draws_ = 0;  // random starts
  SolveAllClasses out_;
  Eigen::MatrixXd flip_starts_;  // queued flip starts, rows [flip_head_, flip_count_) not yet used
  long flip_head_ = 0;
  long flip_count_ = 0;
};

/// Latin-hypercube rounds of `m` starts in [lo, hi] (a permutation of the strata per joint).
class Starts {
 public:
  Starts(const SolveAllSettings& s, int n)
      : s_(s), rng_(s.rng_seed), m_(std::max(1, s.round_size)), round_(m_, n), perm_(static_cast<std::size_t>(m_)), used_(m_),
        row_(n) {}

  const Eigen::VectorXd& next() {
    if (used_ == m_) new_round();
    row_ = round_.row(used_++).transpose();
    return row_;
  }

 private:
  void new_round() {
    const long n = round_.cols();
    for (long j = 0; j < n; ++j) {
      for (int i = 0; i < m_; ++i) perm_[static_cast<std::size_t>(i)] = i;
      for (int i = m_ - 1; i > 0; --i) std::swap(perm_[static_cast<std::size_t>(i)], perm_[static_cast<std::size_t>(rng_.below(i + 1))]);
      for (int i = 0; i < m_; ++i) {
        const double u = (perm_[static_cast<std::size_t>(i)] + rng_.uniform()) / m_;
        round_(i, j) = std::min((1.0 - u) * s_.start_lo[j] + u * s_.start_hi[j], s_.start_hi[j]);
      }
    }
    used_ = 0;
  }

  const SolveAllSettings& s_;
  Stream rng_;
  int m_;
  Eigen::MatrixXd round_;
  std::vector<int> perm_;
  int used_;  // rows of round_ handed out; m_ at first so that the first call draws a round
  Eigen::VectorXd row_;
};

/// Polls settings.control between starts (a start shorter than its poll interval never polls).
class Poller {
 public:
  explicit Poller(const SolveControl* control) : c_(control), last_(std::chrono::steady_clock::now()) {}
  const SolveControl& control() const { return c_ ? *c_ : none_; }
  bool stopped() {
    if (!c_) return false;
    const auto now = std::chrono::steady_clock::now();
    if (c_->poll && std::chrono::duration<double>(now - last_).count() >= c_->poll_interval) {
      c_->poll(c_->poll_context);
      last_ = now;
    }
    return c_->stop && c_->stop->load();
  }

 private:
  const SolveControl* c_;
  SolveControl none_;
  std::chrono::steady_clock::time_point last_;
};

enum class End { No, Done, Time, Stop };

/// Why the loop of solve_all_classes ends before the next start (End::No: it does not).
End loop_end(const ClassSearch& search, const SolveAllSettings& s, Poller& poller, long since_new, long min_starts,
             std::chrono::steady_clock::time_point deadline) {
  if (search.starts() >= s.max_starts || search.count() >= kMaxClasses) return End::Done;
  if (poller.stopped()) return End::Stop;
  if (s.estimate && search.estimate_says_stop(min_starts)) return End::Done;
  if (s.patience > 0 && since_new >= s.patience) return End::Done;
  return std::chrono::steady_clock::now() >= deadline ? End::Time : End::No;
}

void check_settings(const Robot& robot, const Robot& free, const SolveAllSettings& s) {
  const int n = robot.dof();
  if (free.dof() != n) throw InvalidArgument("solve_all: free robot: expected " + std::to_string(n) + " joints, got " + std::to_string(free.dof()));
  if (s.start_lo.size() != n || s.start_hi.size() != n)
    throw InvalidArgument("solve_all: start box: expected " + std::to_string(n) + " joints");
  for (const std::vector<SolutionMap>* maps : {&s.maps, &s.flips})
    for (const SolutionMap& m : *maps)
      if (m.sign.size() != n || m.shift.size() != n) throw InvalidArgument("solve_all: maps: expected " + std::to_string(n) + " joints");
  if (!(s.separation > 0) || s.max_starts < 1 || s.round_size < 1)
    throw InvalidArgument("solve_all: expected separation > 0, max_starts >= 1 and round_size >= 1");
}

}  // namespace

namespace {

/// The turns of each joint for class q: first[j] (the lowest k) and count[j]; false when a
/// limited joint has no turn within its limits, or q is not finite.
bool turns(const Robot& robot, const Eigen::VectorXd& q, Eigen::VectorXd& first, Eigen::VectorXi& count) {
  if (!q.allFinite()) return false;
  for (int j = 0; j < robot.dof(); ++j) {
    first[j] = 0.0;
    count[j] = 1;
    if (robot.links()[static_cast<std::size_t>(j)].type != JointType::Revolute || robot.is_continuous(j)) continue;
    const double k_lo = std::ceil((robot.lower()[j] - q[j]) / kTwoPi - 1e-12);
    const double k_hi = std::floor((robot.upper()[j] - q[j]) / kTwoPi + 1e-12);
    if (k_lo > k_hi) return false;
    first[j] = k_lo;
    count[j] = static_cast<int>(k_hi - k_lo) + 1;
  }
  return true;
}

bool placeable(const Robot& robot) {
  for (int j = 0; j < robot.dof(); ++j) {
    if (robot.links()[static_cast<std::size_t>(j)].type != JointType::Revolute || robot.is_continuous(j)) continue;
    const double lo = robot.lower()[j], hi = robot.upper()[j];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi - lo < 64 * kTwoPi)) return false;
  }
  return true;
}

}  // namespace

namespace {

/// Appends every placement of class q (turns first, count) that is within the limits and the
/// tolerance to rows [k, ...) of `out` (sized for them), advancing k. A placement differs from q by
/// whole turns, so its FK equals q's to rounding (a few ulps of 2πk): when q itself is within half
/// the tolerance, that check stands for its placements; otherwise, and for a placement that the
/// limits clamped (by rounding), each is checked.
void append_placements(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& first,
                       const Eigen::VectorXi& count, const Transform& target, double tolerance,
                       Eigen::MatrixXd& out, long& k) {
  const int n = robot.dof();
  const bool class_checks = largest_pose_error(target, robot.fk(q)) < 0.5 * tolerance;  // q finite: turns()
  Eigen::VectorXi at = Eigen::VectorXi::Zero(n);
  for (long m = count.prod(); m > 0; --m) {
    bool clamped = false;
    for (int j = 0; j < n; ++j) {
      const double v = q[j] + kTwoPi * (first[j] + at[j]);
      out(k, j) = std::min(std::max(v, robot.lower()[j]), robot.upper()[j]);
      clamped = clamped || out(k, j) != v;
    }
    // The row is finite (q is, turns(), and so are its turns) and within the limits (clamped into
    // them): only its pose needs a check.
    if ((class_checks && !clamped) || pose_within(target, robot.fk(out.row(k).transpose()), tolerance)) ++k;
    for (int j = n - 1; j >= 0 && ++at[j] == count[j]; --j) at[j] = 0;  // the last joint varies fastest
  }
}

/// Rows [0, k) of `out` sorted by the distance to seed (continuous joints wrapped), ties in order.
void sorted_rows(const Robot& robot, const Eigen::MatrixXd& out, long k, const Eigen::Ref<const Eigen::VectorXd>& seed,
                 Eigen::MatrixXd& rows) {
  const int n = robot.dof();
  std::vector<double> dist(static_cast<std::size_t>(k));
  for (long i = 0; i < k; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const double d = out(i, j) - seed[j];
      const double w = robot.is_continuous(j) ? wrap(d) : d;
      sum += w * w;
    }
    dist[static_cast<std::size_t>(i)] = std::sqrt(sum);
  }
  std::vector<long> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0L);
  std::stable_sort(order.begin(), order.end(),
                   [&](long a, long b) { return dist[static_cast<std::size_t>(a)] < dist[static_cast<std::size_t>(b)]; });
  rows.resize(k, n);
  for (long i = 0; i < k; ++i) rows.row(i) = out.row(order[static_cast<std::size_t>(i)]);
}

}  // namespace

bool place_classes(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& classes, const Transform& target,
                   double tolerance, const Eigen::Ref<const Eigen::VectorXd>& seed, long max_twins, Eigen::MatrixXd& rows) {
  const int n = robot.dof();
  rows.resize(0, n);
  if (classes.cols() != n || seed.size() != n) throw InvalidArgument("place_classes: expected " + std::to_string(n) + " joints");
  if (!placeable(robot)) return false;
  Eigen::VectorXd first(n), q(n);
  Eigen::VectorXi count(n);
  double total = 0.0;  // placements of every class, sized before any is made
  for (long c = 0; c < classes.rows(); ++c) {
    q = classes.row(c).transpose();
    if (!turns(robot, q, first, count)) continue;
    const double placements = count.cast<double>().prod();
    if (placements > static_cast<double>(max_twins)) return false;
    total += placements;
  }
  Eigen::MatrixXd out(static_cast<long>(total), n);
  long k = 0;
  for (long c = 0; c < classes.rows(); ++c) {
    q = classes.row(c).transpose();
    if (turns(robot, q, first, count)) append_placements(robot, q, first, count, target, tolerance, out, k);
  }
  sorted_rows(robot, out, k, seed, rows);
  return true;
}

SolveAllClasses solve_all_classes(const std::shared_ptr<const Robot>& robot, const std::shared_ptr<const Robot>& free,
                                  const SolverOptions& options, const Transform& target,
                                  const Eigen::Ref<const Eigen::VectorXd>& seed, const SolveAllSettings& settings) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  if (!robot || !free) throw InvalidArgument("solve_all: expected a robot, got null");
  check_settings(*robot, *free, settings);
  Solver first(robot, options);
  Poller poller(settings.control);
  SolveResult result;
  result.q.resize(robot->dof());
  result.step.resize(robot->dof());
  first.solve(target, seed, result, poller.control());  // validates the seed and the options
  Solver solver(free, options);
  SolverOptions polish_options = options;
  polish_options.tolerance = settings.polish_tolerance;
  // From a solution to the search tolerance the sweeps alone converge linearly: the SEARCH step from
  // the second iteration on takes fewer evaluations (UR5 flip results polished to 1e-9: median 28-29
  // -> 22; benchmarks/solve_all_starts.py).
  polish_options.search_switch = 0.0;
  Solver polisher(free, polish_options);
  SolveResult polished;
  polished.q.resize(robot->dof());
  polished.step.resize(robot->dof());
  ClassSearch search(*free, target, settings, options.tolerance);
  Starts starts(settings, robot->dof());
  Eigen::VectorXd start(robot->dof());
  long since_new = search.add(result, polisher, polished, true) ? 0 : 1;
  // Draws before the Good–Turing rule may stop: two rounds; eight when the arm has a count bound
  // (a target whose classes fall short of it is rare, and a small basin is then the likely reason).
  const long min_starts = 1 + (settings.count_bound > 0 ? 8L : 2L) * settings.round_size;
  const Clock::time_point deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(settings.max_time, 1e9)));
  End why = End::No;
  while ((why = loop_end(search, settings, poller, since_new, min_starts, deadline)) == End::No) {
    const bool flip = search.next_flip(start);
    solver.solve(target, flip ? start : starts.next(), result, poller.control());
    since_new = search.add(result, polisher, polished, !flip) ? 0 : since_new + 1;
  }
  return search.finish(why == End::Time, why == End::Stop || poller.stopped());
}

}  // namespace directik
