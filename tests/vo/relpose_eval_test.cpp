#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/features/features.h"
#include "core/util/error.h"
#include "core/vo/relpose_eval.h"
#include "tests/test_support.h"

namespace egonav::vo {
namespace {

TEST(PoseAuc, MatchesSuperGluesDefinition) {
  const double inf = std::numeric_limits<double>::infinity();
  // Recall curve (0,0) (1,1/3) (2,2/3), flat at 2/3 up to 5: area 8/3, / 5.
  EXPECT_NEAR(PoseAuc({2.0, inf, 1.0}, 5), (1.0 / 6 + 0.5 + 2.0) / 5, 1e-12);
  EXPECT_NEAR(PoseAuc({0.0, 0.0}, 10), 1.0, 1e-12);
  EXPECT_NEAR(PoseAuc({inf, inf}, 10), 0.0, 1e-12);
  EXPECT_NEAR(PoseAuc({10.0}, 5), 0.0, 1e-12);
}

TEST(RelPosePairs, MalformedLinesNameTheFileAndLine) {
  egonav::testing::TempDir tmp;
  std::ofstream(tmp / "pairs.txt") << "a.png b.png 0 0 1 2 3\n";
  try {
    ReadRelPosePairs(tmp / "pairs.txt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pairs.txt:1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadRelPosePairs(tmp / "missing.txt"), Error);
}

// Lines that parse but say something else than meant are refused, not
// scored: each had given a plausible number (a column-major T: translation 0,
// direction error 0 on every pair).
TEST(RelPosePairs, MistypedPosesAndIntrinsicsAreRefused) {
  egonav::testing::TempDir tmp;
  const std::string K = "500 0 320 0 500 240 0 0 1 ";
  const std::string R = "1 0 0 0.1 0 1 0 0 0 0 1 0 ";  // rows of [R | t]
  auto refusal = [&](const std::string& line) {
    std::ofstream(tmp / "p.txt") << line << "\n";
    return ::egonav::testing::ErrorOf([&] { ReadRelPosePairs(tmp / "p.txt"); });
  };
  EXPECT_EQ(refusal("a.png b.png 0 0 " + K + K + R + "0 0 0 1"), "") << "a good line";
  EXPECT_NE(refusal("a.png b.png 0 0 " + K + K + R + "0 0 0 1 7").find("found '7'"), std::string::npos);
  EXPECT_NE(refusal("a.png b.png 0 0 " + K + K + "1 0 0 0 0 1 0 0 0 0 1 0 0.1 0 0 1").find("last row"),
            std::string::npos)
      << "column-major";
  EXPECT_NE(refusal("a.png b.png 0 0 " + K + K + "2 0 0 0.1 0 2 0 0 0 0 2 0 0 0 0 1").find("not a rotation"),
            std::string::npos);
  EXPECT_NE(refusal("a.png b.png 0 0 " + K + K + "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1").find("no translation"),
            std::string::npos);
  EXPECT_NE(refusal("a.png b.png 0 0 500 0 320 0 0 500 240 0 0 1 " + K + R + "0 0 0").find("K0"),
            std::string::npos)
      << "a value too many in K0 shifts the rest";
  const std::string message = refusal("a.png b.png 0 0 " + K + "-1 0 320 0 500 240 0 0 1 " + R + "0 0 0 1");
  EXPECT_NE(message.find("p.txt:1"), std::string::npos) << message;
  EXPECT_NE(message.find("K1 needs fx, fy > 0"), std::string::npos) << message;
}

}  // namespace
}  // namespace egonav::vo
