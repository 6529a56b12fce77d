#include "posec/base/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

namespace posec {

unsigned resolve_threads(unsigned requested) {
  return requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

namespace {

// One parallel_for call: its indices, taken one at a time by its caller and by the pool's workers
// that join it, up to `helpers_wanted` of them.
struct Job {
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};
  std::size_t helpers_wanted = 0;
  std::size_t helpers_joined = 0;  // under the pool's mutex
  std::atomic<std::size_t> helpers_busy{0};  // changed under the pool's mutex
  std::exception_ptr error;        // the first a task threw, under the pool's mutex

  [[nodiscard]] bool wants_help() const {
    return helpers_joined < helpers_wanted && next.load(std::memory_order_relaxed) < count;
  }
};

// The threads every parallel_for of the process shares: so that work started on two threads at
// once (a reader parsing ahead and a writer sampling what it has read) divides one budget of
// threads rather than each starting its own. Workers start as the largest request needs them and
// stay until the process ends. A caller always runs its own job's indices too, so a job finishes
// even when every worker is busy elsewhere, and a task may itself call parallel_for.
class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;
    return pool;
  }

  void run(Job& job) {
    {
      std::lock_guard lock(mutex_);
      while (workers_.size() < job.helpers_wanted) {
        workers_.emplace_back([this](const std::stop_token& stop) { serve(stop); });
      }
      jobs_.push_back(&job);
      ++added_;
    }
    work_ready_.notify_all();
    work_on(job);
    // No helper joins once every index is taken; the caller waits for those still running one,
    // briefly by spinning, as they are usually about to finish too.
    spin_until([&] { return job.helpers_busy.load(std::memory_order_acquire) == 0; });
    std::unique_lock lock(mutex_);
    jobs_.remove(&job);
    job_done_.wait(lock, [&] { return job.helpers_busy == 0; });
  }

  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      for (auto& worker : workers_) worker.request_stop();
    }
    work_ready_.notify_all();
    workers_.clear();  // joins
  }

  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

 private:
  WorkerPool() = default;

  void work_on(Job& job) {
    for (std::size_t i = job.next++; i < job.count; i = job.next++) {
      try {
        (*job.task)(i);
      } catch (...) {
        const std::lock_guard lock(mutex_);
        if (!job.error) job.error = std::current_exception();
      }
    }
  }

  void serve(const std::stop_token& stop) {
    std::unique_lock lock(mutex_);
    while (true) {
      Job* job = nullptr;
      work_ready_.wait(lock, [&] {
        job = waiting_job();
        return job != nullptr || stop.stop_requested();
      });
      if (job == nullptr) return;
      ++job->helpers_joined;
      ++job->helpers_busy;
      lock.unlock();
      work_on(*job);
      lock.lock();
      if (--job->helpers_busy == 0) job_done_.notify_all();
      // A loop of short steps (a writer's block after block) starts its next job within
      // microseconds: waiting for it a moment awake saves going to sleep and being woken.
      const std::size_t seen = added_;
      lock.unlock();
      spin_until([&] { return added_.load(std::memory_order_relaxed) != seen || stop.stop_requested(); });
      lock.lock();
    }
  }

  // Waits for done() awake, for at most about 50 µs, yielding the core to any other thread that
  // wants it meanwhile.
  template <typename Done>
  static void spin_until(Done&& done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
    while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  }

  // The oldest job that still wants a helper, under the mutex.
  Job* waiting_job() {
    for (Job* job : jobs_) {
      if (job->wants_help()) return job;
    }
    return nullptr;
  }

  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable job_done_;
  std::list<Job*> jobs_;
  std::atomic<std::size_t> added_{0};  // jobs ever added, changed under the mutex
  std::vector<std::jthread> workers_;
};

}  // namespace

void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& task) {
  const std::size_t workers = std::min<std::size_t>(resolve_threads(threads), count);
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) task(i);
    return;
  }
  Job job;
  job.task = &task;
  job.count = count;
  job.helpers_wanted = workers - 1;
  WorkerPool::instance().run(job);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace posec
