// BackgroundTask and Signal: what the concurrent CRR update relies on.
#include "oril_learning/core/training/background_task.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace oril_learning {
namespace {

TEST(BackgroundTask, InlineRunsAtOnceAndThrowsFromTheConstructor) {
  int runs = 0;
  {
    BackgroundTask task([&] { ++runs; }, /*concurrent=*/false);
    EXPECT_EQ(runs, 1);
    task.Join();
  }
  EXPECT_THROW(BackgroundTask([] { throw std::runtime_error("inline"); },
                              /*concurrent=*/false),
               std::runtime_error);
}

TEST(BackgroundTask, ConcurrentRunsOnAnotherThreadAndJoinRethrows) {
  const std::thread::id caller = std::this_thread::get_id();
  std::thread::id worker;
  BackgroundTask task([&] { worker = std::this_thread::get_id(); },
                      /*concurrent=*/true);
  task.Join();
  EXPECT_NE(worker, caller);

  BackgroundTask failing([] { throw std::runtime_error("side"); },
                         /*concurrent=*/true);
  EXPECT_THROW(failing.Join(), std::runtime_error);
}

TEST(BackgroundTask, TheDestructorWaitsWhileTheCallerUnwinds) {
  std::atomic<bool> finished{false};
  try {
    BackgroundTask task(
        [&] {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
          finished = true;
        },
        /*concurrent=*/true);
    throw std::logic_error("caller fails first");
  } catch (const std::logic_error&) {
    EXPECT_TRUE(finished);  // the task ended before its frame was gone
  }
}

TEST(Signal, WaitReturnsAfterSetAndRethrowsAFailureBeforeIt) {
  Signal set;
  BackgroundTask setter([&] { set.Set(); }, /*concurrent=*/true);
  set.Wait();
  setter.Join();

  // A failure before Set reaches the waiter instead of leaving it waiting.
  Signal never;
  BackgroundTask failing(
      [&] {
        try {
          throw std::runtime_error("before the signal");
        } catch (...) {
          never.Fail(std::current_exception());
          throw;
        }
      },
      /*concurrent=*/true);
  EXPECT_THROW(never.Wait(), std::runtime_error);
  EXPECT_THROW(failing.Join(), std::runtime_error);

  // After Set, Fail is a no-op: the waiter sees the signal.
  Signal late;
  late.Set();
  late.Fail(std::make_exception_ptr(std::runtime_error("after")));
  EXPECT_NO_THROW(late.Wait());
}

}  // namespace
}  // namespace oril_learning
