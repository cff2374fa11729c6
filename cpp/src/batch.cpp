#include "directik/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "directik/error.hpp"

namespace directik {

int batch_thread_count(int threads, long jobs) {
  long t = threads > 0 ? threads : static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(std::max(1L, std::min(t, jobs)));
}

BatchResult solve_batch(const std::shared_ptr<const Model>& model, const SolverOptions& options,
                        const std::vector<Transform>& targets, const Eigen::Ref<const RowMatrixXd>& seeds,
                        int threads) {
  const long N = static_cast<long>(targets.size());
  const int n = model->dof();
  const bool have_seeds = seeds.size() > 0;
  if (have_seeds) {
    detail::check_size("seeds rows", N, seeds.rows());
    detail::check_size("seeds columns", n, seeds.cols());
    detail::check_finite("seeds", seeds.data(), static_cast<long>(seeds.size()));
    for (long k = 0; k < N; ++k) {
      if (!model->within_limits(seeds.row(k).transpose())) {
        throw InvalidArgument("seeds: expected every seed within the joint limits, got row " + std::to_string(k) +
                              " outside them");
      }
    }
  }
  Solver probe(model, options);  // validates the options once, before any thread starts
  const Eigen::VectorXd mid = model->mid_configuration();

  BatchResult out;
  out.q.resize(N, n);
  out.success.assign(static_cast<std::size_t>(N), 0);
  out.status.assign(static_cast<std::size_t>(N), Status::LocalMinimum);
  out.position_error.resize(N);
  out.orientation_error.resize(N);
  out.elapsed.resize(N);
  out.evaluations.assign(static_cast<std::size_t>(N), 0);
  out.restarts.assign(static_cast<std::size_t>(N), 0);

  std::atomic<long> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](Solver& solver) {
    try {
      SolveResult r;
      r.q.resize(n);
      r.step.resize(n);
      Eigen::VectorXd seed(n);
      for (long k = next.fetch_add(1); k < N; k = next.fetch_add(1)) {
        seed = have_seeds ? Eigen::VectorXd(seeds.row(k).transpose()) : mid;
        solver.solve(targets[static_cast<std::size_t>(k)], seed, r);
        const auto i = static_cast<std::size_t>(k);
        out.q.row(k) = r.q.transpose();
        out.success[i] = r.success ? 1 : 0;
        out.status[i] = r.status;
        out.position_error[k] = r.position_error;
        out.orientation_error[k] = r.orientation_error;
        out.elapsed[k] = r.elapsed;
        out.evaluations[i] = r.evaluations;
        out.restarts[i] = r.restarts;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(N);
    }
  };

  const int T = batch_thread_count(threads, N);
  if (T == 1) {
    work(probe);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(T - 1));
    for (int t = 1; t < T; ++t) {
      pool.emplace_back([&] {
        Solver solver(model, options);
        work(solver);
      });
    }
    work(probe);
    for (std::thread& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace directik
