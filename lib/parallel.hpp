// A minimal fork-join pool for short parallel sections (a force evaluation of ~10 us):
// the workers spin on an atomic generation counter instead of sleeping on a condition
// variable, because waking a sleeping thread costs as much as the work itself. Meant for
// runs that own their cores (`--threads 2` on one long job); with more runnable jobs than
// cores a spinning worker only steals time, which is why the tools default to one thread.
#pragma once
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace sj {

class WorkerPool {
 public:
  explicit WorkerPool(int threads) : threads_(threads < 1 ? 1 : threads) {
    for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { loop(t); });
  }
  ~WorkerPool() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    for (auto& w : workers_) w.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }
  // Runs task(t) for t = 0 .. threads - 1 (t = 0 on the calling thread); returns when all
  // are done.
  void run(const std::function<void(int)>& task) {
    if (threads_ == 1) return task(0);
    task_ = &task;
    pending_.store(threads_ - 1, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    task(0);
    while (pending_.load(std::memory_order_acquire) != 0) spin();
  }

 private:
  static void spin() {
#if defined(__x86_64__)
    __builtin_ia32_pause();
#endif
  }
  void loop(int t) {
    long seen = 0;
    for (;;) {
      long g;
      int idle = 0;
      while ((g = generation_.load(std::memory_order_acquire)) == seen) {
        if (++idle > 4096) std::this_thread::yield(), idle = 0;  // be polite between steps
        spin();
      }
      seen = g;
      if (stop_.load(std::memory_order_acquire)) return;
      (*task_)(t);
      pending_.fetch_sub(1, std::memory_order_acq_rel);
    }
  }
  int threads_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace sj
