#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/vo/speed_chain.h"

namespace egonav::vo {
namespace {

IntervalSpeedEvidence Rate(double log_rate, double sigma) {
  IntervalSpeedEvidence e;
  e.log_rate = log_rate;
  e.log_rate_sigma = sigma;
  return e;
}

IntervalSpeedEvidence Linked(double log_rate, double sigma, double log_step, double step_sigma) {
  IntervalSpeedEvidence e = Rate(log_rate, sigma);
  e.linked = true;
  e.log_step = log_step;
  e.log_step_sigma = step_sigma;
  return e;
}

TEST(SpeedChain, UnlinkedIntervalsKeepTheirRates) {
  const std::vector<double> x = FuseIntervalSpeeds({Rate(1.0, 0.3), Rate(-2.0, 0.5), Rate(0.5, 0.3)});
  ASSERT_EQ(x.size(), 3u);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(x[1], -2.0);
  EXPECT_DOUBLE_EQ(x[2], 0.5);
  EXPECT_TRUE(FuseIntervalSpeeds({}).empty());
}

TEST(SpeedChain, ExactLinksGiveTheChainTheRatesMeanLevel) {
  // True log speeds 0, 0.2, -0.1, 0.4; rates off by +-0.3; links exact and far
  // more certain than the rates: the fused speeds have the true shape, shifted
  // by the mean rate error.
  const std::vector<double> truth = {0, 0.2, -0.1, 0.4}, error = {0.3, -0.3, 0.3, -0.1};
  std::vector<IntervalSpeedEvidence> in = {Rate(truth[0] + error[0], 0.3)};
  for (size_t k = 1; k < truth.size(); ++k)
    in.push_back(Linked(truth[k] + error[k], 0.3, truth[k] - truth[k - 1], 1e-4));
  const std::vector<double> x = FuseIntervalSpeeds(in);
  const double mean_error = (0.3 - 0.3 + 0.3 - 0.1) / 4;
  for (size_t k = 0; k < truth.size(); ++k) EXPECT_NEAR(x[k], truth[k] + mean_error, 1e-6) << k;
}

TEST(SpeedChain, WeighsRatesAndLinksByTheirUncertainty) {
  // Two intervals, rates 0 and 1, link says +0 with the same sigma as each
  // rate: least squares puts them 1/3 apart, symmetric about 0.5.
  std::vector<double> x = FuseIntervalSpeeds({Rate(0, 1), Linked(1, 1, 0, 1)});
  EXPECT_NEAR(x[0], 1.0 / 3, 1e-9);
  EXPECT_NEAR(x[1], 2.0 / 3, 1e-9);
  // A slow interval's uncertain rate follows the link from a certain one.
  x = FuseIntervalSpeeds({Rate(0, 0.1), Linked(-1, 1.0, 0.5, 0.05)});
  EXPECT_NEAR(x[0], 0.0, 0.02);
  EXPECT_NEAR(x[1], 0.5, 0.05);
}

TEST(SpeedChain, SeparateChainsAreSolvedApart) {
  std::vector<double> x = FuseIntervalSpeeds(
      {Rate(0, 0.3), Linked(0.4, 0.3, 0, 1e-4), Rate(2, 0.3), Linked(2, 0.3, 1.0, 1e-4)});
  EXPECT_NEAR(x[0], 0.2, 1e-6);
  EXPECT_NEAR(x[1], 0.2, 1e-6);
  EXPECT_NEAR(x[2], 1.5, 1e-6);
  EXPECT_NEAR(x[3], 2.5, 1e-6);
}

IntervalSpeedEvidence WithFloor(IntervalSpeedEvidence e, double log_floor_speed, double sigma) {
  e.has_floor_speed = true;
  e.log_floor_speed = log_floor_speed;
  e.log_floor_speed_sigma = sigma;
  return e;
}

// Two chains walking at the same speed, the second facing a far wall after a
// turn on the spot: its rates are half the first's (log 2 lower). The floor
// says the speeds are equal, in its own unit (heights/s, an offset of 3 in
// log from the rates'): the second chain is lifted to the first.
TEST(SpeedChain, FloorSpeedsLevelChainsThatSawDifferentRanges) {
  const double far = -std::log(2.0), unit = 3.0;
  std::vector<IntervalSpeedEvidence> in = {Rate(0, 0.3), Linked(0, 0.3, 0, 0.05), Linked(0, 0.3, 0, 0.05),
                                           Rate(far, 0.3), Linked(far, 0.3, 0, 0.05), Linked(far, 0.3, 0, 0.05)};
  const std::vector<double> without = FuseIntervalSpeeds(in);
  EXPECT_NEAR(without[3] - without[0], far, 1e-9) << "each chain keeps its own rates' level";
  for (auto& e : in) e = WithFloor(e, unit, 0.1);
  const std::vector<double> with = FuseIntervalSpeeds(in);
  ASSERT_EQ(with.size(), in.size());
  // Each chain's level is its rates' and the floor's, weighted 1/0.3^2 : 1/0.1^2,
  // so a tenth of the rates' gap is left.
  EXPECT_NEAR(with[3] - with[0], 0.1 * far, 1e-6);
  for (size_t k : {1, 2, 4, 5}) EXPECT_NEAR(with[k], with[k < 3 ? 0 : 3], 1e-6) << k;
  // The rates keep the overall level (the floor's unit is unknown): halfway between the two chains.
  EXPECT_NEAR(0.5 * (with[0] + with[3]), 0.5 * far, 1e-6);
}

// A floor speed only on some intervals still carries its chain; the fused
// value is a least-squares optimum (perturbing the offset found raises the cost).
TEST(SpeedChain, FloorSpeedsOnSomeIntervalsMoveTheirWholeChain) {
  std::vector<IntervalSpeedEvidence> in = {Rate(0, 0.3), Linked(0.1, 0.3, 0.1, 0.05), Rate(-1, 0.3),
                                           Linked(-0.9, 0.3, 0.1, 0.05), Linked(-0.8, 0.3, 0.1, 0.05)};
  const std::vector<double> without = FuseIntervalSpeeds(in);
  in[0] = WithFloor(in[0], 5.0, 0.1);
  in[3] = WithFloor(in[3], 5.1, 0.1);  // the second chain's second interval: a little faster than the first chain's
  const std::vector<double> x = FuseIntervalSpeeds(in);
  EXPECT_NEAR(without[3] - without[0], -0.9, 1e-3) << "the rates alone";
  EXPECT_GT(x[3] - x[0], -0.4) << "most of the way to the floors' +0.1";
  EXPECT_LT(x[3] - x[0], 0.1);
  EXPECT_NEAR(x[2], x[3] - 0.1, 0.02) << "its first interval, without a floor, moves with it";
  EXPECT_NEAR(x[4], x[3] + 0.1, 0.02);
}

}  // namespace
}  // namespace egonav::vo
