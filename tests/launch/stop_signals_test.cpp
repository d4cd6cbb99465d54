// StopSignals: SIGINT and SIGTERM set a flag while one lives; the old dispositions return.
#include "launch/stop_signals.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace vivfarm::launch_test {
namespace {

using Handler = void (*)(int);

Handler handler_of(int sig) {
  struct sigaction now {};
  sigaction(sig, nullptr, &now);
  return now.sa_handler;
}

TEST(StopSignals, SigtermSetsTheFlagInsteadOfEndingTheProcess) {
  launch::StopSignals signals;
  EXPECT_FALSE(signals.requested().load());
  std::raise(SIGTERM);  // runs the handler before it returns
  EXPECT_TRUE(signals.requested().load());
}

TEST(StopSignals, SigintSetsItTooAndANewOneStartsClear) {
  {
    launch::StopSignals signals;
    std::raise(SIGINT);
    EXPECT_TRUE(signals.requested().load());
  }
  launch::StopSignals again;
  EXPECT_FALSE(again.requested().load());
}

TEST(StopSignals, TheDispositionsItReplacedComeBack) {
  const Handler before_int = handler_of(SIGINT);
  const Handler before_term = handler_of(SIGTERM);
  {
    launch::StopSignals signals;
    EXPECT_NE(handler_of(SIGINT), before_int);
    EXPECT_NE(handler_of(SIGTERM), before_term);
  }
  EXPECT_EQ(handler_of(SIGINT), before_int);
  EXPECT_EQ(handler_of(SIGTERM), before_term);
}

}  // namespace
}  // namespace vivfarm::launch_test
