#include "core/util/progress.h"

#include <vector>

#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav {
namespace {

TEST(Progress, ReportsAndCancels) {
  std::atomic<bool> cancel{false};
  std::vector<int64_t> seen;
  Progress progress{[&](std::string_view stage, int64_t done, int64_t total) {
                      EXPECT_EQ(stage, "vo");
                      EXPECT_EQ(total, 10);
                      seen.push_back(done);
                    },
                    &cancel};
  progress.Update("vo", 1, 10);
  progress.Update("vo", 2, 10);
  cancel = true;
  EXPECT_THROW(progress.Update("vo", 3, 10), Cancelled);
  EXPECT_EQ(seen, (std::vector<int64_t>{1, 2, 3}));
}

TEST(Progress, EmptyProgressIsANoOp) {
  Progress progress;
  EXPECT_NO_THROW(progress.Update("x", 1, 2));
  EXPECT_FALSE(progress.Cancelled());
}

}  // namespace
}  // namespace egonav
