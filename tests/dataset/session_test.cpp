#include <cmath>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "core/dataset/session.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"
#include "dataset_fixtures.h"
#include "tests/test_support.h"

namespace egonav::dataset {
namespace {

using testing::MakeSession;

void ExpectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << a << "\nvs\n" << b;
}

void ExpectSameSession(const Session& a, const Session& b) {
  EXPECT_EQ(a.schema_version, b.schema_version);
  EXPECT_EQ(a.egonav_version, b.egonav_version);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.source.path, b.source.path);
  EXPECT_EQ(a.source.width, b.source.width);
  EXPECT_EQ(a.source.height, b.source.height);
  EXPECT_EQ(a.source.fps, b.source.fps);
  EXPECT_EQ(a.source.frame_count, b.source.frame_count);
  EXPECT_EQ(a.source.rotation_deg, b.source.rotation_deg);
  EXPECT_EQ(a.source.fingerprint, b.source.fingerprint);
  EXPECT_EQ(a.source.content, b.source.content);
  EXPECT_EQ(geometry::CameraToJson(a.camera), geometry::CameraToJson(b.camera));
  EXPECT_EQ(features::ToJson(a.extractor), features::ToJson(b.extractor));
  EXPECT_EQ(features::ToJson(a.matcher), features::ToJson(b.matcher));
  EXPECT_EQ(vo::ToJson(a.vo), vo::ToJson(b.vo));
  EXPECT_EQ(motion::ToJson(a.motion), motion::ToJson(b.motion));
  EXPECT_EQ(a.mounting.pitch_down_rad, b.mounting.pitch_down_rad);
  EXPECT_EQ(a.mounting.roll_rad, b.mounting.roll_rad);
  EXPECT_EQ(a.mounting.estimated, b.mounting.estimated);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.corrections, b.corrections);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t k = 0; k < a.frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const FrameRecord &x = a.frames[k], &y = b.frames[k];
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.t_s, y.t_s);  // doubles round-trip exactly
    EXPECT_EQ(x.vo.keypoints, y.vo.keypoints);
    EXPECT_EQ(x.vo.matches, y.vo.matches);
    EXPECT_EQ(x.vo.inliers, y.vo.inliers);
    EXPECT_EQ(x.vo.inlier_ratio, y.vo.inlier_ratio);
    EXPECT_EQ(x.vo.parallax_px, y.vo.parallax_px);
    EXPECT_EQ(x.vo.keyframe, y.vo.keyframe);
    EXPECT_EQ(x.vo.status, y.vo.status);
    EXPECT_EQ(x.vo.measured, y.vo.measured);
    EXPECT_EQ(x.motion.t_s, y.motion.t_s);
    EXPECT_EQ(x.motion.dt_s, y.motion.dt_s);
    // Rotations are saved as quaternions rounded to 1e-12 (QuaternionForFile).
    ExpectMatrixNear(x.motion.prev_R_curr, y.motion.prev_R_curr, 4e-12);
    EXPECT_EQ(x.motion.direction_in_prev, y.motion.direction_in_prev);
    EXPECT_EQ(x.motion.rotation_valid, y.motion.rotation_valid);
    EXPECT_EQ(x.motion.translation_valid, y.motion.translation_valid);
    EXPECT_EQ(x.motion.stationary, y.motion.stationary);
    ExpectMatrixNear(x.world_from_cam.linear(), y.world_from_cam.linear(), 4e-12);
    EXPECT_EQ(x.world_from_cam.translation(), y.world_from_cam.translation());
    EXPECT_EQ(y.world_from_cam.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
    EXPECT_EQ(x.signals.v_raw, y.signals.v_raw);
    EXPECT_EQ(x.signals.w_raw, y.signals.w_raw);
    EXPECT_EQ(x.signals.v_clipped, y.signals.v_clipped);
    EXPECT_EQ(x.signals.w_clipped, y.signals.w_clipped);
    EXPECT_EQ(x.signals.v_median, y.signals.v_median);
    EXPECT_EQ(x.signals.w_median, y.signals.w_median);
    EXPECT_EQ(x.signals.v_filtered, y.signals.v_filtered);
    EXPECT_EQ(x.signals.w_filtered, y.signals.w_filtered);
    EXPECT_EQ(x.signals.valid, y.signals.valid);
    EXPECT_EQ(x.signals.v_valid, y.signals.v_valid);
    EXPECT_EQ(x.signals.w_valid, y.signals.w_valid);
    EXPECT_EQ(x.signals.discrete, y.signals.discrete);
    EXPECT_EQ(x.signals.action, y.signals.action);
  }
}

TEST(SessionJson, RoundTripKeepsEveryField) {
  Session s = MakeSession(60);
  ASSERT_FALSE(s.source.content.empty());
  ExpectSameSession(s, SessionFromJson(SessionToJson(s), "mem"));
  s.source.content = {};  // a session from before schema 5
  EXPECT_FALSE(SessionToJson(s)["source"].contains("content_signature")) << "left out, not written empty";
  ExpectSameSession(s, SessionFromJson(SessionToJson(s), "mem"));
}

TEST(SessionJson, SaveLoadRoundTripAndOneRowPerLine) {
  ::egonav::testing::TempDir dir;
  Session s = MakeSession(45);
  SaveSession(s, dir / "s.json");
  ExpectSameSession(s, LoadSession(dir / "s.json"));
  // Frame rows are compact lines: the file has about one line per frame, not per value.
  std::ifstream in(dir / "s.json");
  int lines = 0;
  std::string second;
  for (std::string line; std::getline(in, line);)
    if (++lines == 2) second = line;
  EXPECT_EQ(second, " \"schema_version\": " + std::to_string(kSessionSchemaVersion) + ",");  // the version comes first
  EXPECT_GT(lines, 45);
  EXPECT_LT(lines, 45 + 220);  // the header: fields, episodes, the picture's thumbnails (4 lines each)
  // The saved document is the JSON that SessionToJson produces.
  EXPECT_EQ(ReadJsonFile(dir / "s.json", "test"), SessionToJson(s));
}

// A session's head (what batch listings and replacements read) is read up to
// the frame table, which is most of the file; a file in another key order is
// read in full.
TEST(SessionJson, HeadIsReadWithoutTheFrameTable) {
  ::egonav::testing::TempDir dir;
  Session s = MakeSession(45);
  s.source.path = "/videos/a \"quoted\" {name}.mp4";  // braces and quotes inside strings do not count
  SaveSession(s, dir / "s.json");
  nlohmann::json full = SessionToJson(s);
  full.erase("frames");
  const std::optional<nlohmann::json> head = ReadSessionHead(dir / "s.json");
  ASSERT_TRUE(head);
  EXPECT_EQ(*head, full);
  // The frame table damaged past the head: the head is still read, so its bytes were not.
  std::string text = ReadFileBytes(dir / "s.json", "test");
  const size_t rows = text.find("\"rows\"");
  ASSERT_NE(rows, std::string::npos);
  WriteFileAtomic(dir / "cut.json", text.substr(0, rows + 20));
  ASSERT_TRUE(ReadSessionHead(dir / "cut.json"));
  EXPECT_EQ(*ReadSessionHead(dir / "cut.json"), full);
  // The frames first (a file rewritten by another tool): every key is still there.
  std::string frames_first = "{\"frames\": " + SessionToJson(s)["frames"].dump();
  for (auto it = full.begin(); it != full.end(); ++it) frames_first += ", " + nlohmann::json(it.key()).dump() + ": " + it.value().dump();
  WriteFileAtomic(dir / "reordered.json", frames_first + "}");
  ASSERT_TRUE(ReadSessionHead(dir / "reordered.json"));
  EXPECT_EQ(*ReadSessionHead(dir / "reordered.json"), full);
  EXPECT_FALSE(ReadSessionHead(dir / "missing.json"));
}

// An unedited session saves the same bytes again: the rotations' conversions
// back and forth had moved their last digits on every save (version-control
// diffs full of noise). The first save rounds them to 1e-12.
TEST(SessionJson, ResavingAnUneditedSessionWritesTheSameBytes) {
  ::egonav::testing::TempDir dir;
  Session s = MakeSession(120);
  for (size_t k = 0; k < s.frames.size(); ++k) {  // rotations about every axis, near 180 deg too
    const double a = 0.05 * static_cast<double>(k);
    s.frames[k].motion.prev_R_curr = Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.frames[k].world_from_cam.linear() = Eigen::AngleAxisd(3.14159 - 0.01 * a, Eigen::Vector3d(0.3, -1, 0.2).normalized())
                                              .toRotationMatrix();
  }
  SaveSession(s, dir / "first.json");
  const Session loaded = LoadSession(dir / "first.json");
  for (size_t k = 0; k < s.frames.size(); ++k)
    EXPECT_LT((loaded.frames[k].world_from_cam.linear() - s.frames[k].world_from_cam.linear()).norm(), 1e-11);
  SaveSession(loaded, dir / "second.json");
  SaveSession(LoadSession(dir / "second.json"), dir / "third.json");
  const std::string second = ReadFileBytes(dir / "second.json", "test");
  EXPECT_EQ(second, ReadFileBytes(dir / "first.json", "test"));
  EXPECT_EQ(second, ReadFileBytes(dir / "third.json", "test"));
}

TEST(SessionJson, EmptySessionRoundTrips) {
  Session s;
  s.camera = geometry::CameraFromHorizontalFov(640, 480, 60);
  Session back = SessionFromJson(SessionToJson(s), "mem");
  EXPECT_TRUE(back.frames.empty());
  EXPECT_TRUE(back.episodes.empty());
}

// Expects SessionFromJson(j) to throw an Error whose message contains every `parts`.
void ExpectError(const nlohmann::json& j, std::initializer_list<std::string> parts) {
  try {
    SessionFromJson(j, "/x/s.json");
    ADD_FAILURE() << "no error for: " << j.dump().substr(0, 200);
  } catch (const Error& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

nlohmann::json ValidJson() { return SessionToJson(MakeSession(30)); }

TEST(SessionJson, WrongTypeInFrameRowNamesRowAndColumn) {
  nlohmann::json j = ValidJson();
  auto& columns = j["frames"]["columns"];
  size_t t_col = std::find(columns.begin(), columns.end(), "t_s") - columns.begin();
  j["frames"]["rows"][12][t_col] = "soon";
  ExpectError(j, {"session: /x/s.json: field 'frames[12].t_s' has the wrong type"});
}

TEST(SessionJson, BadCellsAndRowsAreNamed) {
  auto col = [](const nlohmann::json& j, const std::string& name) {
    const auto& c = j["frames"]["columns"];
    return static_cast<size_t>(std::find(c.begin(), c.end(), name) - c.begin());
  };
  nlohmann::json j = ValidJson();
  j["frames"]["rows"][3][col(j, "action")] = "fly_up";
  ExpectError(j, {"frames[3].action", "fly_up"});
  j = ValidJson();
  j["frames"]["rows"][4][col(j, "vo_status")] = "great";
  ExpectError(j, {"frames[4].vo_status", "great"});
  j = ValidJson();
  j["frames"]["rows"][5][col(j, "vo_keypoints")] = 1.5;
  ExpectError(j, {"frames[5].vo_keypoints", "wrong type"});
  j = ValidJson();
  j["frames"]["rows"][6].erase(0);
  ExpectError(j, {"frames[6]", "values, expected"});
  j = ValidJson();
  j["frames"]["rows"][7][col(j, "index")] = 2;
  ExpectError(j, {"frames[7].index", "larger than the previous"});
  // Frame times that go back would repeat one frame over an exported episode.
  j = ValidJson();
  j["frames"]["rows"][7][col(j, "t_s")] = -5.0;
  ExpectError(j, {"frames[7].t_s", "must not be smaller than the previous frame's"});
  j = ValidJson();
  for (const char* q : {"world_qx", "world_qy", "world_qz", "world_qw"}) j["frames"]["rows"][8][col(j, q)] = 0.0;
  ExpectError(j, {"frames[8].world_q", "zero quaternion"});
}

TEST(SessionJson, ColumnsAreFoundByNameAndChecked) {
  // Reordered columns read the same.
  nlohmann::json j = ValidJson();
  Session expected = SessionFromJson(j, "mem");
  std::reverse(j["frames"]["columns"].begin(), j["frames"]["columns"].end());
  for (auto& row : j["frames"]["rows"]) std::reverse(row.begin(), row.end());
  ExpectSameSession(expected, SessionFromJson(j, "mem"));

  j = ValidJson();
  j["frames"]["columns"][1] = "time";
  ExpectError(j, {"frames.columns", "unknown column 'time'"});
  j = ValidJson();
  j["frames"]["columns"].erase(j["frames"]["columns"].size() - 1);
  for (auto& row : j["frames"]["rows"]) row.erase(row.size() - 1);
  ExpectError(j, {"frames.columns", "lacks the column 'action'"});
}

// Written before E's pose was polished: that run did not polish, and the
// options say so (the studio recomputes its inlier overlays with them).
TEST(SessionJson, FilesFromBeforeThePolishedEssentialSayItWasNotPolished) {
  nlohmann::json j = ValidJson();
  ASSERT_TRUE(j["vo"].contains("refine_essential"));
  EXPECT_TRUE(SessionFromJson(j, "mem").vo.refine_essential);
  j["vo"]["refine_essential"] = false;
  EXPECT_FALSE(SessionFromJson(j, "mem").vo.refine_essential);
  j["vo"].erase("refine_essential");
  EXPECT_FALSE(SessionFromJson(j, "mem").vo.refine_essential);
}

// The camera's look off its path: a number, null when unknown (NaN), and
// absent in files written before it was measured.
TEST(SessionJson, GazeOffPathRoundTripsAndIsUnknownWhenMissing) {
  nlohmann::json j = ValidJson();
  j["gaze_off_path_median_deg"] = 21.5;
  Session s = SessionFromJson(j, "mem");
  EXPECT_DOUBLE_EQ(s.gaze_off_path_median_deg, 21.5);
  EXPECT_DOUBLE_EQ(SessionToJson(s).at("gaze_off_path_median_deg").get<double>(), 21.5);
  j.erase("gaze_off_path_median_deg");
  s = SessionFromJson(j, "mem");
  EXPECT_TRUE(std::isnan(s.gaze_off_path_median_deg));
  EXPECT_TRUE(SessionToJson(s).at("gaze_off_path_median_deg").is_null());
  j["gaze_off_path_median_deg"] = nullptr;
  EXPECT_TRUE(std::isnan(SessionFromJson(j, "mem").gaze_off_path_median_deg));
  j["gaze_off_path_median_deg"] = "far";
  EXPECT_THROW(SessionFromJson(j, "mem"), Error);
}

TEST(SessionJson, FilesWithoutTheParallaxRateColumnLoad) {
  // Written before the column existed: loads, the rate stays "not measured".
  nlohmann::json j = ValidJson();
  auto& columns = j["frames"]["columns"];
  size_t col = std::find(columns.begin(), columns.end(), "motion_parallax_rate_px_s") - columns.begin();
  ASSERT_LT(col, columns.size());
  columns.erase(col);
  for (auto& row : j["frames"]["rows"]) row.erase(col);
  Session s = SessionFromJson(j, "mem");
  ASSERT_FALSE(s.frames.empty());
  for (const auto& f : s.frames) EXPECT_EQ(f.motion.parallax_rate_px_s, 0.0);
}

TEST(SessionJson, MissingAndWrongFieldsAreNamed) {
  nlohmann::json j = ValidJson();
  j["source"].erase("fps");
  ExpectError(j, {"/x/s.json", "field 'source.fps' is missing"});
  j = ValidJson();
  j.erase("frames");
  ExpectError(j, {"field 'frames' is missing"});
  j = ValidJson();
  j["episodes"][1]["range"] = {10, 5};
  ExpectError(j, {"episodes[1].range", "non-empty"});
  j = ValidJson();
  j["episodes"][1]["id"] = "ep000";
  ExpectError(j, {"episodes[1].id", "repeats"});
  j = ValidJson();
  j["episodes"][0]["range"] = {0, 31};
  ExpectError(j, {"episodes[0].range", "outside the session's frames [0, 30)"});
  j = ValidJson();
  j["corrections"][0]["action"] = 3;
  ExpectError(j, {"corrections[0].action"});
  j = ValidJson();
  j["corrections"][0]["range"] = {20, 40};
  ExpectError(j, {"corrections[0].range", "outside the session's frames [0, 30)"});
  j = ValidJson();
  j["episodes"][0]["tags"]["fruit"] = 7;
  ExpectError(j, {"episodes[0].tags.fruit"});
  j = ValidJson();
  j["vo"]["min_parallax_px"] = "six";
  ExpectError(j, {"/x/s.json", "in 'vo'", "min_parallax_px"});
  j = ValidJson();
  j["motion"]["kalman_q"] = -1;
  ExpectError(j, {"/x/s.json", "in 'motion'", "kalman_q"});
  j = ValidJson();
  j["motion"]["kalman_q"] = nullptr;  // had loaded as the default preset's value
  ExpectError(j, {"/x/s.json", "in 'motion'", "'kalman_q' is null"});
  j = ValidJson();
  j["vo"]["min_parallax_px"] = nullptr;
  ExpectError(j, {"/x/s.json", "in 'vo'", "'min_parallax_px' is null"});
  // Another JSON file given for a session is named as such (it had been "field 'schema_version' is missing").
  ExpectError(nlohmann::json{{"mode", "walk"}, {"seed", 1}}, {"/x/s.json", "is not an egonav session"});
  j = ValidJson();
  j["surprise"] = 1;
  ExpectError(j, {"field 'surprise' is not a known field"});
  ExpectError(nlohmann::json::array(), {"/x/s.json", "must be a JSON object"});
}

// The picture's thumbnails are checked as they are read: their hex pixels,
// their count against the size, their order.
TEST(SessionJson, ContentSignatureIsChecked) {
  nlohmann::json j = ValidJson();
  nlohmann::json& samples = j["source"]["content_signature"]["samples"];
  ASSERT_GE(samples.size(), 2u);
  samples[1]["grey"] = "zz";
  ExpectError(j, {"source.content_signature.samples[1].grey", "is not hex pixels"});
  j = ValidJson();
  j["source"]["content_signature"]["samples"][0]["grey"] = "00ff";
  ExpectError(j, {"source.content_signature.samples[0].grey", "holds 2 pixels, not width x height = 144"});
  j = ValidJson();
  j["source"]["content_signature"]["samples"][1]["frame"] = 0;
  ExpectError(j, {"source.content_signature.samples[1].frame", "must be after the one before"});
  j = ValidJson();
  j["source"]["content_signature"]["width"] = 0;
  ExpectError(j, {"source.content_signature.width", "[1, 256]"});
  j = ValidJson();
  j["source"]["content_signature"]["samples"] = nlohmann::json::array();  // would have dropped the check in silence
  ExpectError(j, {"source.content_signature.samples", "is empty"});
  j = ValidJson();
  j["source"]["content_signature"]["samples"][1]["frame"] = 30;  // the session has frames [0, 30)
  ExpectError(j, {"source.content_signature.samples[1].frame", "one of the session's frames [0, 30)"});
}

TEST(SessionJson, NewerSchemaIsRejectedNamingBothVersions) {
  nlohmann::json j = ValidJson();
  j["schema_version"] = kSessionSchemaVersion + 1;
  ExpectError(j, {"/x/s.json", "schema_version " + std::to_string(kSessionSchemaVersion + 1),
                  "(" + std::to_string(kSessionSchemaVersion) + ")"});
  j["schema_version"] = "1";
  ExpectError(j, {"field 'schema_version' has the wrong type"});
}

TEST(SessionJson, MalformedFileNamesFileAndOffset) {
  ::egonav::testing::TempDir dir;
  std::ofstream(dir / "bad.json") << "{\"schema_version\": 1, \"frames\": [";
  try {
    LoadSession(dir / "bad.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "bad.json").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadSession(dir / "missing.json"), Error);
}

TEST(SessionJson, FailedSaveLeavesPreviousFileIntact) {
  ::egonav::testing::TempDir dir;
  Session s = MakeSession(20);
  SaveSession(s, dir / "s.json");
  const std::string before = ReadFileBytes(dir / "s.json", "test");
  // Not UTF-8: serialisation fails part way (after the frames are formatted).
  Session broken = s;
  broken.episodes[0].instruction = std::string("caf\xe9", 4);
  try {
    SaveSession(broken, dir / "s.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "s.json").string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileBytes(dir / "s.json", "test"), before);
  // No temporary file left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
  // A directory that cannot take the file: clear error naming it.
  EXPECT_THROW(SaveSession(s, dir / "no_such_dir" / "s.json"), Error);
}

}  // namespace
}  // namespace egonav::dataset
