// A piece of an update run on a second thread (ATen's inter-op pool) beside
// the caller, or inline. ROS-free.
#ifndef ORIL_LEARNING_CORE_BACKGROUND_TASK_H_
#define ORIL_LEARNING_CORE_BACKGROUND_TASK_H_

#include <ATen/Parallel.h>

#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <utility>

namespace oril_learning {

// Runs `work` on ATen's inter-op thread pool when `concurrent`, else at once
// on the calling thread. Join() waits and rethrows what `work` threw. The
// destructor waits too (without rethrowing): `work` may refer to the
// caller's locals, so it must not outlive them when the caller unwinds.
class BackgroundTask {
 public:
  BackgroundTask(std::function<void()> work, bool concurrent) {
    auto done = std::make_shared<std::promise<void>>();
    future_ = done->get_future();
    auto run = [work = std::move(work), done] {
      try {
        work();
        done->set_value();
      } catch (...) {
        done->set_exception(std::current_exception());
      }
    };
    // at::launch carries the caller's thread-local state (grad mode) over;
    // the pool's threads run with the process's intra-op thread count.
    if (concurrent) {
      at::launch(std::move(run));
    } else {
      run();
    }
  }
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;
  ~BackgroundTask() {
    if (future_.valid()) future_.wait();
  }

  void Join() { future_.get(); }

 private:
  std::future<void> future_;
};

// A one-time signal from a BackgroundTask to its caller (e.g. "my random
// draw is done, draw yours"). Fail() passes an exception on instead, so a
// waiter never waits for a signal that will not come.
class Signal {
 public:
  Signal() : future_(promise_.get_future()) {}
  void Set() {
    promise_.set_value();
    set_ = true;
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

#endif  // ORIL_LEARNING_CORE_BACKGROUND_TASK_H_
