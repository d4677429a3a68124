#include <fstream>

#include <gtest/gtest.h>

#include "core/dataset/actions_csv.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav::dataset {
namespace {

using motion::Action;

std::string ErrorOf(const std::filesystem::path& p) {
  return testing::ErrorOf([&] { ReadActionsCsv(p); });
}

TEST(ActionsCsv, RoundTrip) {
  ::egonav::testing::TempDir dir;
  std::vector<ActionRow> rows;
  for (int k = 0; k < 30; ++k) {
    Action a = Action::FromIndex(k % motion::kNumActions);
    motion::BaseCommand c = motion::ToBaseCommand(a, 0.2, 0.4);
    rows.push_back({k * 2, k / 30.0, a, c.linear_m_s, c.angular_rad_s, k % 2 ? "manual" : "automatic"});
  }
  WriteActionsCsv(dir / "a.csv", rows);
  std::vector<ActionRow> back = ReadActionsCsv(dir / "a.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].frame, rows[i].frame);
    EXPECT_NEAR(back[i].t_s, rows[i].t_s, 1e-6);
    EXPECT_EQ(back[i].action, rows[i].action);
    EXPECT_DOUBLE_EQ(back[i].linear_m_s, rows[i].linear_m_s);
    EXPECT_DOUBLE_EQ(back[i].angular_rad_s, rows[i].angular_rad_s);
    EXPECT_EQ(back[i].source, rows[i].source);
  }
  std::ifstream in(dir / "a.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "frame,t_s,linear,angular,action,linear_m_s,angular_rad_s,source");
  EXPECT_EQ(first, "0,0.000000,1,1,forward_left,0.2,0.4,automatic");
}

TEST(ActionsCsv, ColumnsByNameExtraColumnsAndCrLf) {
  ::egonav::testing::TempDir dir;
  std::ofstream(dir / "a.csv") << "note,action,frame\r\nhello,stop_right,3\r\n,backward_straight,7\r\n\r\n";
  std::vector<ActionRow> rows = ReadActionsCsv(dir / "a.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].frame, 3);
  EXPECT_EQ(rows[0].action, (Action{motion::Linear::kStop, motion::Angular::kRight}));
  EXPECT_EQ(rows[1].action, (Action{motion::Linear::kBackward, motion::Angular::kStraight}));
  EXPECT_EQ(rows[1].source, "");
}

TEST(ActionsCsv, ErrorsNameFileAndLine) {
  ::egonav::testing::TempDir dir;
  const auto p = dir / "a.csv";
  std::ofstream(p) << "frame,t_s\n0,0.0\n";
  EXPECT_NE(ErrorOf(p).find(p.string() + ":1"), std::string::npos) << ErrorOf(p);
  EXPECT_NE(ErrorOf(p).find("'action'"), std::string::npos);
  std::ofstream(p) << "frame,action\n0,stop_straight\n1x,stop_left\n";
  EXPECT_NE(ErrorOf(p).find(p.string() + ":3"), std::string::npos) << ErrorOf(p);
  EXPECT_NE(ErrorOf(p).find("'1x' is not a number"), std::string::npos) << ErrorOf(p);
  std::ofstream(p) << "frame,action\n0,stop_straight\n1,jump\n";
  EXPECT_NE(ErrorOf(p).find(p.string() + ":3"), std::string::npos) << ErrorOf(p);
  std::ofstream(p) << "frame,action,linear\n0,stop_straight,1\n";
  EXPECT_NE(ErrorOf(p).find("disagrees"), std::string::npos) << ErrorOf(p);
  std::ofstream(p) << "frame,action\n0\n";
  EXPECT_NE(ErrorOf(p).find(p.string() + ":2"), std::string::npos) << ErrorOf(p);
  std::ofstream(p) << "frame,action\n5,stop_straight\n5,stop_straight\n";
  EXPECT_NE(ErrorOf(p).find("must increase"), std::string::npos) << ErrorOf(p);
  std::ofstream(p) << "";
  EXPECT_NE(ErrorOf(p).find("empty"), std::string::npos) << ErrorOf(p);
  EXPECT_NE(ErrorOf(dir / "none.csv").find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace egonav::dataset
