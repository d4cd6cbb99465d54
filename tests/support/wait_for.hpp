// Waiting in a test for what another process or thread makes happen (a port listened on,
// a file written, a case leased, a count reached): the condition is polled every few
// milliseconds until it holds or a deadline passes, never assumed after a fixed sleep. A
// wait that holds returns as soon as it does, so a bound can be generous for a loaded
// machine at no cost on an idle one; one that does not hold says what it waited for.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

namespace vivfarm::test_support {

// Between two polls: short beside every bound the tests wait with (a second and more),
// long beside one poll (a waitpid, a scan of /proc, a read-only open of a study).
inline constexpr std::chrono::milliseconds kPollInterval{10};

// Polls `holds()` until it returns true or `bound` has passed; it is polled once more
// after the deadline, so a condition that holds by then counts. Success, or a failure
// naming `what` and the bound, for EXPECT_TRUE / ASSERT_TRUE (or an `if`):
//   ASSERT_TRUE(wait_for("the coordinator's endpoint file", [&] { return fs::exists(f); },
//                        std::chrono::seconds(30))) << log;
template <class Condition>
::testing::AssertionResult wait_for(const std::string& what, Condition holds, std::chrono::milliseconds bound,
                                    std::chrono::milliseconds every = kPollInterval) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  for (;;) {
    const bool last = std::chrono::steady_clock::now() >= deadline;
    if (holds()) return ::testing::AssertionSuccess();
    if (last) {
      return ::testing::AssertionFailure() << "waited " << bound.count() << " ms for " << what << ", in vain";
    }
    std::this_thread::sleep_for(every);
  }
}

}  // namespace vivfarm::test_support
