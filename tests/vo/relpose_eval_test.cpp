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

}  // namespace
}  // namespace egonav::vo
