#pragma once
/// Progress and cancellation shared between a long job (render, conversion) and its front end.
/// The job calls advance() as it finishes work and checks cancelled() between chunks; the
/// front end polls fraction() from another thread and calls cancel() on Ctrl-C.

#include <atomic>
#include <cstddef>

#include "envmap/core/error.h"

namespace envmap {

class Progress {
 public:
  Progress() = default;
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets the amount of work the job will report (e.g. pixels), and resets what is done.
  void start(std::size_t total) {
    m_total.store(total);
    m_done.store(0);
  }
  /// Thread-safe; called by workers.
  void advance(std::size_t work) { m_done.fetch_add(work, std::memory_order_relaxed); }
  /// Fraction done in [0, 1].
  double fraction() const {
    const std::size_t total = m_total.load();
    if (total == 0) return 0.0;
    const double f = double(m_done.load(std::memory_order_relaxed)) / double(total);
    return f > 1.0 ? 1.0 : f;
  }
  void cancel() { m_cancelled.store(true); }
  bool cancelled() const { return m_cancelled.load(std::memory_order_relaxed); }
  /// Throws Cancelled if cancel() was called; workers call it between chunks.
  void throw_if_cancelled() const {
    if (cancelled()) throw Cancelled("cancelled");
  }

 private:
  std::atomic<std::size_t> m_total{0};
  std::atomic<std::size_t> m_done{0};
  std::atomic<bool> m_cancelled{false};
};

/// A Progress* that may be null: jobs take `Progress* progress = nullptr`.
inline void advance(Progress* progress, std::size_t work) {
  if (progress) progress->advance(work);
}
inline void throw_if_cancelled(const Progress* progress) {
  if (progress) progress->throw_if_cancelled();
}

}  // namespace envmap
