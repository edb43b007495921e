// Loop safety (issue 9, points 1, 2, 5): every command sent is finite and
// within control.max_velocity, a non-finite T_c stops the loop with zero
// velocity (exit 3), SIGINT/SIGTERM make the row's command zero and end the
// run with 128 + the signal.
#include <gtest/gtest.h>

#include <csignal>

#include "Cli.h"
#include "CommandSafety.h"
#include "LoopSafety.h"

using namespace primservo;

namespace {

vpColVector screw(std::initializer_list<double> values) {
  vpColVector v(6);
  unsigned i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

const VelocityLimits kLimits{0.1, 10 * M_PI / 180};  // 0.1 m/s, 10 deg/s

}  // namespace

TEST(CommandSafety, WithinTheLimitsTheCommandIsSentAsItIs) {
  const SafeCommand c = limitCommand(screw({0.05, -0.02, 0.01, 0.1, 0, -0.05}), kLimits);
  EXPECT_TRUE(c.finite);
  EXPECT_FALSE(c.saturated);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(c.applied[i], c.commanded[i]);
}

TEST(CommandSafety, BeyondTheLimitsTheWholeScrewIsScaledKeepingItsDirection) {
  // vx is 3x its limit, wz 2x: the scale is 1/3 for every axis.
  const SafeCommand c = limitCommand(screw({0.3, 0.03, 0, 0, 0, -2 * kLimits.rotation}), kLimits);
  ASSERT_TRUE(c.finite);
  EXPECT_TRUE(c.saturated);
  EXPECT_NEAR(c.applied[0], 0.1, 1e-15);
  EXPECT_NEAR(c.applied[1], 0.01, 1e-15);
  EXPECT_NEAR(c.applied[5], -2.0 / 3.0 * kLimits.rotation, 1e-15);
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::fabs(c.applied[i]), i < 3 ? kLimits.translation : kLimits.rotation);
}

TEST(CommandSafety, AnAbsurdCommandIsBroughtDownToTheLimit) {
  // lambda = 1e300 once gave v = 1e299 m/s with exit 0.
  const SafeCommand c = limitCommand(screw({1e299, -1e299, 0, 0, 0, 0}), kLimits);
  ASSERT_TRUE(c.finite);
  EXPECT_DOUBLE_EQ(c.applied[0], 0.1);
  EXPECT_DOUBLE_EQ(c.applied[1], -0.1);
}

TEST(CommandSafety, ANonFiniteCommandIsNeverSent) {
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    const SafeCommand c = limitCommand(screw({0.01, bad, 0, 0, 0, 0}), kLimits);
    EXPECT_FALSE(c.finite);
    for (double v : c.applied) EXPECT_EQ(v, 0.0);
    EXPECT_TRUE(std::isnan(c.commanded[1]) || std::isinf(c.commanded[1]));
  }
}

TEST(LoopSafety, ANonFiniteCommandStopsTheLoopWithExitThree) {
  LoopSafety safety(kLimits);
  LogRow row;
  RunOutcome outcome;
  const SafeCommand ok = safety.command(0, screw({0.01, 0, 0, 0, 0, 0}), row);
  EXPECT_FALSE(safety.mustStop(ok, outcome, 0));
  const SafeCommand bad = safety.command(1, screw({NAN, 0, 0, 0, 0, 0}), row);
  for (double v : row.v) EXPECT_EQ(v, 0.0);  // the row logs zero sent
  EXPECT_TRUE(std::isnan(row.v_cmd[0]));     // and the command as computed
  EXPECT_TRUE(safety.mustStop(bad, outcome, 1));
  ASSERT_TRUE(outcome.command_stopped_at);
  EXPECT_EQ(*outcome.command_stopped_at, 1);
  EXPECT_NE(outcome.reason.find("non-finite"), std::string::npos) << outcome.reason;
  outcome.iterations_done = 2;
  EXPECT_EQ(finishRun(outcome, ::testing::TempDir(), true), kExitTrackingLost);
}

TEST(LoopSafety, SaturatedRowsAreMarkedAndCounted) {
  LoopSafety safety(kLimits);
  RunOutcome outcome;
  for (int k = 0; k < 3; ++k) {
    LogRow row;
    const SafeCommand c = safety.command(k, screw({k == 1 ? 0.01 : 0.5, 0, 0, 0, 0, 0}), row);
    EXPECT_EQ(row.saturated, k != 1);
    EXPECT_LE(row.v[0], kLimits.translation);
    EXPECT_FALSE(safety.mustStop(c, outcome, k));
  }
  EXPECT_EQ(outcome.saturated_count, 2);
}

class Signals : public ::testing::TestWithParam<int> {};

TEST_P(Signals, ASignalMakesTheRowsCommandZeroAndEndsTheRunWithItsStatus) {
  StopRequest::clear();
  {
    LoopSafety safety(kLimits);
    RunOutcome outcome;
    LogRow row;
    SafeCommand c = safety.command(0, screw({0.05, 0, 0, 0, 0, 0.1}), row);
    EXPECT_FALSE(safety.mustStop(c, outcome, 0));
    std::raise(GetParam());  // caught: the process goes on
    c = safety.command(1, screw({0.05, 0, 0, 0, 0, 0.1}), row);
    for (double v : row.v) EXPECT_EQ(v, 0.0);
    EXPECT_DOUBLE_EQ(row.v_cmd[0], 0.05);
    EXPECT_TRUE(safety.mustStop(c, outcome, 1));
    EXPECT_EQ(outcome.interrupted_by, GetParam() == SIGINT ? "SIGINT" : "SIGTERM");
    outcome.iterations_done = 2;
    EXPECT_EQ(finishRun(outcome, ::testing::TempDir(), true), 128 + GetParam());
  }
  StopRequest::clear();
}

// The race the executable test once lost: a signal that arrives after a row's
// command was chosen (non-zero) but before the loop asks whether to stop must
// not end the run on that row; the next row sends zero and ends it.
TEST_P(Signals, ASignalBetweenTheCommandAndTheStopCheckEndsTheRunOnTheNextRow) {
  StopRequest::clear();
  {
    LoopSafety safety(kLimits);
    RunOutcome outcome;
    LogRow row;
    SafeCommand c = safety.command(0, screw({0.05, 0, 0, 0, 0, 0.1}), row);
    EXPECT_DOUBLE_EQ(row.v[0], 0.05);
    std::raise(GetParam());
    EXPECT_FALSE(safety.mustStop(c, outcome, 0)) << "the row sent a non-zero command";
    c = safety.command(1, screw({0.05, 0, 0, 0, 0, 0.1}), row);
    for (double v : row.v) EXPECT_EQ(v, 0.0);
    EXPECT_TRUE(safety.mustStop(c, outcome, 1));
  }
  StopRequest::clear();
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, Signals, ::testing::Values(SIGINT, SIGTERM));
