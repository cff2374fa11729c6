#include "directik/batch.hpp"
#include "batch/batch_poller.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "robot/checks.hpp"
#include "directik/error.hpp"

namespace directik {

void BatchResult::resize(long N, int n) {
  const auto count = static_cast<std::size_t>(N);
  q.resize(N, n);
  success.assign(count, 0);
  status.assign(count, Status::LocalMinimum);
  position_error.resize(N);
  orientation_error.resize(N);
  elapsed.resize(N);
  evaluations.assign(count, 0);
  restarts.assign(count, 0);
}

void BatchResult::store(long k, const SolveResult& r) {
  const auto i = static_cast<std::size_t>(k);
  q.row(k) = r.q.transpose();
  success[i] = r.success ? 1 : 0;
  status[i] = r.status;
  position_error[k] = r.position_error;
  orientation_error[k] = r.orientation_error;
  elapsed[k] = r.elapsed;
  evaluations[i] = r.evaluations;
  restarts[i] = r.restarts;
}

int batch_thread_count(int threads, long jobs) {
  const long cores = static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  // More threads than a few per core only cost memory (a workspace each) and start-up time.
  const long t = threads > 0 ? std::min<long>(threads, 4 * cores) : cores;
  return static_cast<int>(std::max(1L, std::min(t, jobs)));
}

namespace detail {

BatchPoller::BatchPoller(BatchControl* control)
    : control_(control), last_(std::chrono::steady_clock::now()) {}

bool BatchPoller::stopped() const { return control_ != nullptr && control_->stop.load(std::memory_order_relaxed); }

void BatchPoller::solved() {
  if (control_ != nullptr) control_->done.fetch_add(1, std::memory_order_relaxed);
}

void BatchPoller::poll(bool force) {
  if (control_ == nullptr || !control_->poll || stopped()) return;  // after a stop, poll never runs again
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < control_->poll_interval) return;
  last_ = now;
  if (!control_->poll()) control_->stop.store(true);
}

SolveControl BatchPoller::solve_control(bool calling) {
  SolveControl c;
  if (control_ == nullptr) return c;
  c.stop = &control_->stop;
  if (calling && control_->poll) {
    c.poll = [](void* self) { static_cast<BatchPoller*>(self)->poll(false); };
    c.poll_context = this;
    c.poll_interval = control_->poll_interval;
  }
  return c;
}

void BatchPoller::finish(const char* what, long total) const {
  if (control_ == nullptr) return;
  const long done = control_->done.load();
  if (control_->stop.load() && done < total) {
    throw Interrupted(std::string(what) + ": stopped after " + std::to_string(done) + " of " + std::to_string(total) +
                      " targets");
  }
}

}  // namespace detail

BatchResult solve_batch(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                        const std::vector<Transform>& targets, const Eigen::Ref<const RowMatrixXd>& seeds,
                        int threads, BatchControl* control) {
  return solve_batch(robot, options, pose_tasks(targets), seeds, threads, control);
}

namespace {

/// Every seed row checked before anything is solved, so a bad one is reported with its index.
void check_seeds(const Robot& robot, const Eigen::Ref<const RowMatrixXd>& seeds, long N) {
  detail::check_size("seeds rows", N, seeds.rows());
  detail::check_size("seeds columns", robot.dof(), seeds.cols());
  Eigen::VectorXd row(robot.dof());
  for (long k = 0; k < N; ++k) {
    row = seeds.row(k).transpose();
    detail::check_seed(robot, row, "seeds[" + std::to_string(k) + "]");
  }
}

/// Runs worker(false) on T - 1 new threads and worker(true) on this one, then waits for the
/// others while polling (a stop requested now ends their queues too). A thread that cannot be
/// started (resource limits) leaves its share to the ones running: nothing is lost but
/// parallelism. worker must not throw.
template <typename Worker>
void run_on_threads(int T, detail::BatchPoller& poller, const BatchControl* control, Worker&& worker) {
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(T - 1));
  std::mutex running_mutex;
  std::condition_variable running_cv;
  int running = 0;
  try {
    for (int t = 1; t < T; ++t) {
      std::lock_guard<std::mutex> lock(running_mutex);
      pool.emplace_back([&] {
        worker(false);
        std::lock_guard<std::mutex> done(running_mutex);
        --running;
        running_cv.notify_all();
      });
      ++running;  // after emplace_back: a thread that did not start is not waited for
    }
  } catch (const std::system_error&) {
  }
  worker(true);
  const auto interval = std::chrono::duration<double>(control != nullptr ? control->poll_interval : 1.0);
  std::unique_lock<std::mutex> lock(running_mutex);
  while (!running_cv.wait_for(lock, interval, [&] { return running == 0; })) {
    lock.unlock();
    poller.poll(true);
    lock.lock();
  }
  lock.unlock();
  for (std::thread& th : pool) th.join();
}

}  // namespace

BatchResult solve_batch(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                        const std::vector<Task>& targets, const Eigen::Ref<const RowMatrixXd>& seeds,
                        int threads, BatchControl* control) {
  if (!robot) throw InvalidArgument("solve_batch: expected a robot, got null");
  const long N = static_cast<long>(targets.size());
  const int n = robot->dof();
  const bool have_seeds = seeds.size() > 0;
  if (have_seeds) check_seeds(*robot, seeds, N);
  Solver probe(robot, options);  // validates the options once, before any thread starts
  const Eigen::VectorXd mid = robot->mid_configuration();

  BatchResult out;
  out.resize(N, n);

  std::atomic<long> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto fail = [&] {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    next.store(N);
  };
  detail::BatchPoller poller(control);
  // calling: the calling thread's loop, the only one that runs control->poll (also during its
  // solves); every solve in flight watches the stop flag.
  auto work = [&](Solver& solver, bool calling) {
    const SolveControl solve_control = poller.solve_control(calling);
    SolveResult r;
    r.q.resize(n);
    r.step.resize(n);
    Eigen::VectorXd seed(n);
    for (long k = next.fetch_add(1); k < N && !poller.stopped(); k = next.fetch_add(1)) {
      if (have_seeds) {
        seed = seeds.row(k).transpose();
      } else {
        seed = mid;
      }
      solver.solve(targets[static_cast<std::size_t>(k)], seed, r, solve_control);
      if (r.status == Status::Interrupted) break;  // stopped mid-solve: not solved, not counted
      out.store(k, r);
      poller.solved();
      if (calling) poller.poll(false);
    }
  };
  // Each thread has its own Solver (workspace); the calling thread uses the probe.
  auto worker = [&](bool calling) {
    try {
      if (calling) {
        work(probe, true);
      } else {
        Solver solver(robot, options);
        work(solver, false);
      }
    } catch (...) {
      fail();
    }
  };
  const int T = batch_thread_count(threads, N);
  if (T == 1) {
    worker(true);
  } else {
    run_on_threads(T, poller, control, worker);
  }
  if (failure) std::rethrow_exception(failure);
  poller.finish("solve_batch", N);
  return out;
}

}  // namespace directik
