#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"

namespace egonav::motion {
namespace {
using V = std::vector<double>;

TEST(Filters, ClipLimitsBothEnds) {
  EXPECT_EQ(Clip({-2, -0.1, 0, 0.4, 9}, -0.3, 0.3), (V{-0.3, -0.1, 0, 0.3, 0.3}));
}

TEST(Filters, HoldInvalidCarriesLastValidAndBackfillsTheStart) {
  V x = {9, 9, 1, 9, 2, 9, 9};
  std::vector<bool> ok = {false, false, true, false, true, false, false};
  EXPECT_EQ(HoldInvalid(x, ok), (V{1, 1, 1, 1, 2, 2, 2}));
  EXPECT_EQ(HoldInvalid({5, 6}, {false, false}), (V{0, 0}));
}

TEST(Filters, CenteredMedianRemovesSpikesWithoutDelay) {
  V x = {0, 10, 0, 0, 0, 0, 1, 1, 1, 1, 1};
  V m = MedianFilter(x, 5, true);
  // Spike gone; the step at index 6 stays at index 6.
  EXPECT_EQ(m, (V{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
}

TEST(Filters, CausalMedianDelaysAStepByHalfTheWindow) {
  V x = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1};
  V m = MedianFilter(x, 5, false);
  // Window [k-4, k]: majority of ones from k = 8 on -> delay 2 = (5-1)/2.
  EXPECT_EQ(m, (V{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(MedianFilter(x, 1, false), x);
  EXPECT_THROW(MedianFilter(x, 4, true), Error);
}

TEST(Filters, MedianAtTheEdgesUsesTheTruncatedWindow) {
  // k = 0 centered: {4, 1, 2} -> 2; k = 1: {4, 1, 2, 3} -> (2 + 3) / 2.
  V m = MedianFilter({4, 1, 2, 3, 0}, 5, true);
  EXPECT_DOUBLE_EQ(m[0], 2.0);
  EXPECT_DOUBLE_EQ(m[1], 2.5);
}

TEST(Filters, KalmanFirstStepsByHand) {
  // x0 = z0 = 0, P0 = r = 1. k=1: Pp = 1 + 1 = 2, K = 2/3, x = 2/3 * 3 = 2, P = 2/3.
  V x = KalmanFilter({0, 3, 3}, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(x[0], 0.0);
  EXPECT_DOUBLE_EQ(x[1], 2.0);
  // k=2: Pp = 2/3 + 1 = 5/3, K = 5/8, x = 2 + 5/8 * (3 - 2) = 2.625.
  EXPECT_DOUBLE_EQ(x[2], 2.625);
}

// Unmeasured samples (VO failed) are predicted, not updated: the value held
// through a gap is not data. By hand: k=1 unmeasured keeps x = 0, P = 1 + 1;
// k=2: Pp = 3, K = 3/4, x = 3/4 * 4 = 3.
TEST(Filters, UnmeasuredSamplesAreNotData) {
  const std::vector<bool> measured = {true, false, true};
  V x = KalmanFilter({0, 100, 4}, 1.0, 1.0, measured);
  EXPECT_DOUBLE_EQ(x[1], 0.0);
  EXPECT_DOUBLE_EQ(x[2], 3.0);
  // The smoother passes across a gap from the value before to the value
  // after, whatever was held in it.
  V z(60, 0.0);
  std::vector<bool> m(60, true);
  for (int k = 20; k < 40; ++k) z[k] = 5.0, m[k] = false;
  for (int k = 40; k < 60; ++k) z[k] = 1.0;
  const V s = RtsSmoother(z, 0.01, 1.0, m);
  for (int k = 20; k < 40; ++k) {
    EXPECT_GT(s[k], -0.05) << k;
    EXPECT_LT(s[k], 1.05) << k << ": the held 5 is not taken for data";
  }
  EXPECT_LT(s[21], s[38]) << "it rises towards the value after";
  EXPECT_THROW(RtsSmoother(z, 0.01, 1.0, std::vector<bool>(3, true)), Error);
}

TEST(Filters, KalmanWithPublishedNoiseLagsAboutTenFrames) {
  // Step from 0 to 1 at frame 100: R/Q = 100 -> steady gain ~0.095, time
  // constant ~10 frames: 63 % reached after ~10 frames.
  V z(300, 0.0);
  for (size_t k = 100; k < z.size(); ++k) z[k] = 1.0;
  V x = KalmanFilter(z, 0.005, 0.5);
  int lag = 0;
  while (x[100 + lag] < 0.632) ++lag;
  EXPECT_GE(lag, 8);
  EXPECT_LE(lag, 12);
  EXPECT_NEAR(x.back(), 1.0, 1e-6);
  for (size_t k = 0; k < 100; ++k) EXPECT_NEAR(x[k], 0.0, 1e-12);  // causal: no anticipation
}

TEST(Filters, RtsIsZeroLagAndSymmetricOnAStep) {
  V z(300, 0.0);
  for (size_t k = 150; k < z.size(); ++k) z[k] = 1.0;
  V s = RtsSmoother(z, 0.005, 0.5);
  // The half-way crossing sits at the step (between 149 and 150), not 10 frames later.
  EXPECT_LT(s[148], 0.5);
  EXPECT_GT(s[151], 0.5);
  EXPECT_NEAR(s[149] + s[150], 1.0, 0.02);
  EXPECT_NEAR(s[140] + s[159], 1.0, 0.02);  // antisymmetric around the step
}

TEST(Filters, RtsReducesNoiseMoreThanTheFilterAndKeepsTheMean) {
  V z(2000);
  uint32_t seed = 1;
  for (double& v : z) {  // deterministic uniform noise, variance 1/12 * 4 = 1/3
    seed = seed * 1664525u + 1013904223u;
    v = 0.7 + 2.0 * (seed / 4294967296.0 - 0.5);
  }
  V f = KalmanFilter(z, 0.005, 0.5), s = RtsSmoother(z, 0.005, 0.5);
  auto rms = [](const V& x) {
    double e = 0;
    for (size_t k = 100; k < x.size() - 100; ++k) e += (x[k] - 0.7) * (x[k] - 0.7);
    return std::sqrt(e / (x.size() - 200));
  };
  EXPECT_LT(rms(s), rms(f));
  EXPECT_LT(rms(f), 0.2);
  EXPECT_THROW(RtsSmoother(z, 0, 1), Error);
}

}  // namespace
}  // namespace egonav::motion
