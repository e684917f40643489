// A piece of an update run on a second thread (ATen's inter-op pool) beside
// the caller, or inline. ROS-free.
#ifndef ORIL_LEARNING_CORE_TRAINING_BACKGROUND_TASK_H_
#define ORIL_LEARNING_CORE_TRAINING_BACKGROUND_TASK_H_

#include <ATen/Parallel.h>

#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <utility>

namespace oril_learning {

// Runs `work` on ATen's inter-op thread pool when `concurrent`, else at once
// on the calling thread (and then an exception leaves the constructor).
// Join() waits and rethrows what `work` threw. The destructor waits too
// (without rethrowing): `work` may refer to the caller's locals, so it must
// not outlive them when the caller unwinds.
class BackgroundTask {
 public:
  BackgroundTask(std::function<void()> work, bool concurrent) {
    if (!concurrent) {
      work();
      return;
    }
    auto done = std::make_shared<std::promise<void>>();
    future_ = done->get_future();
    // at::launch carries the caller's thread-local state (grad mode) over.
    // The pool's threads took the intra-op thread count of the process when
    // the pool started (ATen's init_num_threads), not any later one.
    at::launch([work = std::move(work), done] {
      try {
        work();
        done->set_value();
      } catch (...) {
        done->set_exception(std::current_exception());
      }
    });
  }
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;
  ~BackgroundTask() {
    if (future_.valid()) future_.wait();
  }

  // Once only.
  void Join() {
    if (future_.valid()) future_.get();
  }

 private:
  std::future<void> future_;  // invalid when run inline
};

// A one-time signal from a BackgroundTask to its caller (e.g. "my random
// draw is done, draw yours"). Fail() passes an exception on instead, so a
// waiter never waits for a signal that will not come.
class Signal {
 public:
  Signal() : future_(promise_.get_future()) {}
  void Set() {
    set_ = true;
    promise_.set_value();
  }
  void Fail(std::exception_ptr error) {
    if (!set_) promise_.set_exception(std::move(error));
    set_ = true;
  }
  // Waits for Set (returns) or Fail (rethrows). Once only.
  void Wait() { future_.get(); }

 private:
  std::promise<void> promise_;
  std::future<void> future_;
  bool set_ = false;  // by the setting thread only
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_TRAINING_BACKGROUND_TASK_H_
