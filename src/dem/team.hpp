#pragma once
// A fixed team of threads for the DEM step's short parallel passes (two or three per step, each
// 20-300 us on the paper's plate scene). Workers poll an epoch counter, so a pass starts within
// a fraction of a microsecond; a thread pool whose workers go to sleep between passes (TBB's
// arena did) pays a kernel wake-up per pass, which took a fifth of the 2-thread step. A worker
// that has polled for kIdleSleep without work sleeps on a condition variable, so an idle World
// (between sweep angles, while writing files) costs no CPU.
//
// run(f) calls f(t) for t in [0, T): t = 0 on the caller, the others on the workers, and
// returns when all have finished. f must not throw (the DEM passes do not: their checks run
// after the pass, on the caller). Not reentrant: one run at a time, from one thread.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GRFT_DEM_PAUSE() _mm_pause()
#else
#define GRFT_DEM_PAUSE() std::this_thread::yield()
#endif

namespace grft::dem::detail {

class Team {
 public:
  explicit Team(int threads) : threads_(threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
  }
  ~Team() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true, std::memory_order_relaxed);
      epoch_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  int size() const { return threads_; }

  template <class F>
  void run(F& f) {
    if (threads_ == 1) {
      f(0);
      return;
    }
    call_ = [](void* ctx, int t) { (*static_cast<F*>(ctx))(t); };
    ctx_ = &f;
    pending_.store(threads_ - 1, std::memory_order_relaxed);
    {
      // Under the lock: a worker deciding to sleep re-checks the epoch under it (no lost wake-up).
      std::lock_guard<std::mutex> lock(mutex_);
      epoch_.fetch_add(1, std::memory_order_release);
    }
    if (sleepers_.load(std::memory_order_acquire) > 0) wake_.notify_all();
    f(0);
    while (pending_.load(std::memory_order_acquire) != 0) GRFT_DEM_PAUSE();
  }

 private:
  static constexpr auto kIdleSleep = std::chrono::milliseconds(2);
  int threads_;
  std::vector<std::thread> workers_;
  std::atomic<std::uint64_t> epoch_{0};
  std::atomic<int> pending_{0};
  std::atomic<int> sleepers_{0};
  void (*call_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false};

  void work(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      std::uint64_t e = epoch_.load(std::memory_order_acquire);
      if (e == seen) {
        auto since = std::chrono::steady_clock::now();
        for (unsigned polls = 1; (e = epoch_.load(std::memory_order_acquire)) == seen; ++polls) {
          GRFT_DEM_PAUSE();
          if (polls % 1024 == 0 && std::chrono::steady_clock::now() - since > kIdleSleep) {
            std::unique_lock<std::mutex> lock(mutex_);
            sleepers_.fetch_add(1, std::memory_order_acq_rel);
            wake_.wait(lock, [&] { return epoch_.load(std::memory_order_acquire) != seen; });
            sleepers_.fetch_sub(1, std::memory_order_acq_rel);
            since = std::chrono::steady_clock::now();
          }
        }
      }
      seen = e;
      if (stop_.load(std::memory_order_relaxed)) return;  // ordered by the epoch's acquire
      call_(ctx_, t);
      pending_.fetch_sub(1, std::memory_order_release);
    }
  }
};

}  // namespace grft::dem::detail
