#include <gtest/gtest.h>

#include "core/dataset/episodes.h"
#include "dataset_fixtures.h"
#include "tests/test_support.h"

namespace egonav::dataset {
namespace {
using egonav::testing::ErrorOf;

TEST(Episodes, SplitKeepsMetadataAndClipsPrompts) {
  Session s = testing::MakeSession(90);  // ep000 [0, 60) prompts [0,30) [30,60); ep001 [60, 90)
  std::vector<Episode> out = SplitEpisode(s, "ep000", 20);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, "ep000");
  EXPECT_EQ(out[0].range, (FrameRange{0, 20}));
  EXPECT_EQ(out[1].id, "ep002");  // first free id
  EXPECT_EQ(out[1].range, (FrameRange{20, 60}));
  EXPECT_EQ(out[1].instruction, s.episodes[0].instruction);
  EXPECT_EQ(out[1].tags, s.episodes[0].tags);
  EXPECT_EQ(out[2], s.episodes[1]);
  ASSERT_EQ(out[0].prompts.size(), 1u);
  EXPECT_EQ(out[0].prompts[0].range, (FrameRange{0, 20}));
  ASSERT_EQ(out[1].prompts.size(), 2u);
  EXPECT_EQ(out[1].prompts[0].range, (FrameRange{20, 30}));
  EXPECT_EQ(out[1].prompts[1].range, (FrameRange{30, 60}));
  EXPECT_EQ(s.episodes.size(), 2u);  // input untouched
  EXPECT_EQ(SplitEpisode(s, "ep000", 30, "walk_b")[1].id, "walk_b");
}

// What the HDF5 export stores per sample (/egonav/prompt).
TEST(Episodes, PromptAtAFrameIsItsSpansElseTheInstruction) {
  Episode e;
  e.range = {0, 100};
  e.instruction = "Find the apple.";
  e.prompts = {{{10, 50}, "walk to the table"}, {{40, 60}, "turn left at it"}};
  EXPECT_EQ(PromptAt(e, 5), "Find the apple.");
  EXPECT_EQ(PromptAt(e, 10), "walk to the table");
  EXPECT_EQ(PromptAt(e, 45), "turn left at it") << "the later span refines the earlier";
  EXPECT_EQ(PromptAt(e, 59), "turn left at it");
  EXPECT_EQ(PromptAt(e, 60), "Find the apple.");
}

TEST(Episodes, SplitRejectsBadArguments) {
  Session s = testing::MakeSession(90);
  EXPECT_THROW(SplitEpisode(s, "nope", 20), Error);
  EXPECT_THROW(SplitEpisode(s, "ep000", 0), Error);   // first part would be empty
  EXPECT_THROW(SplitEpisode(s, "ep000", 60), Error);  // second part would be empty
  EXPECT_THROW(SplitEpisode(s, "ep000", 20, "ep001"), Error);  // id taken
  try {
    SplitEpisode(s, "ep000", 75);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ep000"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("[0, 60)"), std::string::npos) << e.what();
  }
}

TEST(Episodes, TrimAddRemove) {
  Session s = testing::MakeSession(90);
  std::vector<Episode> out = TrimEpisode(s, "ep000", {10, 40});
  EXPECT_EQ(out[0].range, (FrameRange{10, 40}));
  ASSERT_EQ(out[0].prompts.size(), 2u);
  EXPECT_EQ(out[0].prompts[0].range, (FrameRange{10, 30}));
  EXPECT_EQ(out[0].prompts[1].range, (FrameRange{30, 40}));
  EXPECT_EQ(TrimEpisode(s, "ep000", {35, 60})[0].prompts.size(), 1u);
  EXPECT_THROW(TrimEpisode(s, "ep000", {40, 40}), Error);
  EXPECT_THROW(TrimEpisode(s, "ep000", {-1, 40}), Error);
  EXPECT_THROW(TrimEpisode(s, "ep000", {0, 91}), Error);
  Episode e;
  e.range = {5, 15};
  out = AddEpisode(s, e);
  EXPECT_EQ(out.back().id, "ep002");
  EXPECT_EQ(NextEpisodeId(s), "ep002");
  e.id = "ep001";
  EXPECT_THROW(AddEpisode(s, e), Error);
  out = RemoveEpisode(s, "ep000");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, "ep001");
  EXPECT_THROW(RemoveEpisode(s, "zzz"), Error);
  EXPECT_EQ(FindEpisode(s, "ep001"), 1u);
}

// The boundary a split made moves as one: both episodes follow it, prompts
// are clipped, and neither episode may become empty.
TEST(Episodes, MovingASharedEdgeMovesBothEpisodes) {
  Session s = testing::MakeSession(90);  // ep000 [0, 60) prompts [0,30) [30,60); ep001 [60, 90)
  std::vector<Episode> out = MoveEpisodeEdge(s, 60, 45);
  EXPECT_EQ(out[0].range, (FrameRange{0, 45}));
  EXPECT_EQ(out[1].range, (FrameRange{45, 90}));
  ASSERT_EQ(out[0].prompts.size(), 2u);
  EXPECT_EQ(out[0].prompts[1].range, (FrameRange{30, 45}));
  out = MoveEpisodeEdge(s, 60, 70);
  EXPECT_EQ(out[0].range, (FrameRange{0, 70}));
  EXPECT_EQ(out[1].range, (FrameRange{70, 90}));
  EXPECT_EQ(out[0].prompts[1].range, (FrameRange{30, 60})) << "a prompt does not grow with its episode";
  EXPECT_EQ(MoveEpisodeEdge(s, 0, 10)[0].range, (FrameRange{10, 60})) << "an edge of one episode moves alone";
  auto limits = [&](int64_t edge) {
    const EdgeLimits l = EpisodeEdgeLimits(s, edge);
    return std::make_pair(l.first_frame, l.last_frame);
  };
  EXPECT_EQ(limits(60), std::make_pair(int64_t{1}, int64_t{89}));
  EXPECT_EQ(limits(0), std::make_pair(int64_t{0}, int64_t{59}));
  EXPECT_EQ(limits(90), std::make_pair(int64_t{61}, int64_t{90}));
  EXPECT_THROW(EpisodeEdgeLimits(s, 50), Error);
  EXPECT_NE(ErrorOf([&] { MoveEpisodeEdge(s, 60, 90); }).find("ep001: cannot move its edge at frame 60 to 90: "
                                                                "[60, 90) would become empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MoveEpisodeEdge(s, 50, 55); }).find("no episode begins or ends at frame 50"),
            std::string::npos);
  EXPECT_THROW(MoveEpisodeEdge(s, 90, 95), Error) << "past the session's frames";
}

// An edge stops at the next episode: dragging ep000's end over ep001 had
// made them share frames, exported twice, with ep001 drawn over the overlap.
TEST(Episodes, AnEdgeDoesNotMoveIntoAnotherEpisode) {
  Session s = testing::MakeSession(90);
  s.episodes[0].range = {0, 30};
  s.episodes[0].prompts = {};
  s.episodes[1].range = {50, 80};
  const EdgeLimits end_of_first = EpisodeEdgeLimits(s, 30);
  EXPECT_EQ(end_of_first.first_frame, 1);
  EXPECT_EQ(end_of_first.last_frame, 50) << "up to where ep001 begins";
  const EdgeLimits begin_of_second = EpisodeEdgeLimits(s, 50);
  EXPECT_EQ(begin_of_second.first_frame, 30) << "back to where ep000 ends";
  EXPECT_EQ(begin_of_second.last_frame, 79);
  EXPECT_EQ(MoveEpisodeEdge(s, 30, 50)[0].range, (FrameRange{0, 50})) << "touching is fine";
  EXPECT_NE(ErrorOf([&] { MoveEpisodeEdge(s, 30, 60); })
                .find("ep000: cannot move its edge at frame 30 to 60: it would run into ep001 [50, 80)"),
            std::string::npos);
  EXPECT_THROW(MoveEpisodeEdge(s, 50, 20), Error);
  EXPECT_EQ(EpisodeEdgeLimits(s, 80).last_frame, 90) << "nothing after ep001";
  // Episodes that share frames already (one made inside another on purpose)
  // do not block each other's edges.
  s.episodes[1].range = {10, 20};
  EXPECT_EQ(MoveEpisodeEdge(s, 0, 15)[0].range, (FrameRange{15, 30}));
  EXPECT_EQ(EpisodeEdgeLimits(s, 0).last_frame, 29);
}

}  // namespace
}  // namespace egonav::dataset
