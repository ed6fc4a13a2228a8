#pragma once
// Runs a long C++ job from Python: GIL released, progress forwarded, Ctrl-C honoured.
#include <pybind11/pybind11.h>

#include <chrono>
#include <future>
#include <utility>

#include "envmap/core/progress.h"

namespace envmap::bindings {

/// Runs job(progress) on a worker thread while the calling thread, every 50 ms, forwards
/// progress.fraction() to `callback` (a callable taking a float, or None) and checks for
/// Ctrl-C. On Ctrl-C or an exception from the callback, the job is cancelled, waited for,
/// and the Python exception re-raised; the job's own exceptions propagate unchanged.
template <typename Job>
auto run_job(Job&& job, const pybind11::object& callback = pybind11::none()) {
  namespace py = pybind11;
  Progress progress;
  auto future = std::async(std::launch::async, [&]() { return job(progress); });
  auto cancel_and_wait = [&]() {
    progress.cancel();
    py::gil_scoped_release release;
    future.wait();
  };
  for (;;) {
    {
      py::gil_scoped_release release;
      if (future.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      cancel_and_wait();
      throw py::error_already_set();
    }
    if (!callback.is_none()) {
      try {
        callback(progress.fraction());
      } catch (...) {
        cancel_and_wait();
        throw;
      }
    }
  }
  if (!callback.is_none()) callback(1.0);
  return future.get();
}

}  // namespace envmap::bindings
