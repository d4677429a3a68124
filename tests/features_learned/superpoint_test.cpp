// SuperPoint against the outputs of the original PyTorch code (golden_superpoint,
// seeded random weights), plus bad weights and degenerate images.
#include <gtest/gtest.h>

#include <map>

#include "core/features/learned/learned_features.h"
#include "core/util/atomic_file.h"
#include "tests/features_learned/golden_util.h"
#include "tests/test_support.h"

namespace egonav::features {
namespace {

using testing_util::MaxAbsDiff;
using testing_util::ReadF32Matrix;
using testing_util::ReadU8Image;

SuperPointOptions GoldenOptions(const std::filesystem::path& dir, int max_keypoints) {
  SuperPointOptions o;
  o.weights_path = (dir / "superpoint_random_seed0.pth").string();
  o.nms_radius_px = 4;
  o.keypoint_threshold = 0.005f;
  o.remove_borders_px = 4;
  o.max_keypoints = max_keypoints;
  return o;
}

// Keypoints equal as sets; scores and descriptors compared per keypoint.
void ExpectMatchesGolden(const Features& f, const std::filesystem::path& prefix, double* max_score_err,
                         double* max_desc_err) {
  cv::Mat kp = ReadF32Matrix(prefix.string() + "_keypoints.npy");
  cv::Mat sc = ReadF32Matrix(prefix.string() + "_scores.npy");
  cv::Mat desc = ReadF32Matrix(prefix.string() + "_descriptors.npy");
  ASSERT_EQ(static_cast<int>(f.size()), kp.rows) << prefix;
  std::map<std::pair<int, int>, int> ours;
  for (size_t i = 0; i < f.size(); ++i) {
    const cv::Point2f p = f.keypoints_px[i];
    ASSERT_EQ(p.x, std::round(p.x));
    ours[{static_cast<int>(p.x), static_cast<int>(p.y)}] = static_cast<int>(i);
  }
  ASSERT_EQ(ours.size(), f.size());
  ASSERT_EQ(f.descriptors.cols, 256);
  for (int r = 0; r < kp.rows; ++r) {
    auto it = ours.find({static_cast<int>(kp.at<float>(r, 0)), static_cast<int>(kp.at<float>(r, 1))});
    ASSERT_NE(it, ours.end()) << prefix << ": golden keypoint " << kp.row(r) << " missing";
    *max_score_err = std::max(*max_score_err, static_cast<double>(std::abs(f.scores[it->second] - sc.at<float>(r))));
    *max_desc_err = std::max(*max_desc_err, cv::norm(f.descriptors.row(it->second), desc.row(r), cv::NORM_INF));
  }
}

// Every convolution path gives the reference numbers: oneDNN Winograd (the
// default), oneDNN direct through ATen, channels-last, plain NCHW.
class SuperPointLayouts : public ::testing::TestWithParam<int> {};

TEST_P(SuperPointLayouts, Top1024OnAllImagesMatchReference) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  SuperPointOptions o = GoldenOptions(dir, 1024);
  o.onednn_layout = GetParam() <= 1;
  o.winograd = GetParam() == 0;
  o.channels_last = GetParam() == 2;
  SuperPoint sp(o);
  double score_err = 0, desc_err = 0;
  int images = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    cv::Mat image = ReadU8Image(entry.path() / "input_u8.npy");
    Features f = sp.Extract(image);
    EXPECT_EQ(f.image_size, image.size());
    ExpectMatchesGolden(f, entry.path() / "max1024", &score_err, &desc_err);
    // Top-k keeps the reference's descending-score order.
    for (size_t i = 1; i < f.size(); ++i) EXPECT_GE(f.scores[i - 1], f.scores[i]);
    ++images;
  }
  EXPECT_EQ(images, 6);
  std::cout << "SuperPoint max1024 (layout " << GetParam() << "): max |score err| " << score_err
            << ", max |descriptor err| " << desc_err << "\n";
  EXPECT_LE(score_err, 1e-5);
  EXPECT_LE(desc_err, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(WinogradOneDnnChannelsLastPlain, SuperPointLayouts, ::testing::Values(0, 1, 2, 3));

TEST(SuperPointGolden, AllKeypointsInRasterOrder) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  SuperPoint sp(GoldenOptions(dir, -1));
  for (const char* id : {"tum_1341847981.726650", "kitti06-12_native"}) {
    Features f = sp.Extract(ReadU8Image(dir / id / "input_u8.npy"));
    double score_err = 0, desc_err = 0;
    ExpectMatchesGolden(f, dir / id / "maxall", &score_err, &desc_err);
    cv::Mat kp = ReadF32Matrix(dir / id / "maxall_keypoints.npy");
    for (int r = 0; r < kp.rows; ++r) {
      ASSERT_EQ(f.keypoints_px[r].x, kp.at<float>(r, 0)) << id << " keypoint " << r;
      ASSERT_EQ(f.keypoints_px[r].y, kp.at<float>(r, 1)) << id << " keypoint " << r;
    }
    std::cout << id << " maxall (" << f.size() << "): max |score err| " << score_err << ", max |descriptor err| "
              << desc_err << "\n";
    EXPECT_LE(score_err, 1e-5);
    EXPECT_LE(desc_err, 1e-5);
    // Not a multiple of 8: keypoints only come from the 368 x 1224 score map, inside the border.
    for (const cv::Point2f& p : f.keypoints_px) {
      EXPECT_GE(p.x, 4);
      EXPECT_GE(p.y, 4);
      EXPECT_LT(p.x, f.image_size.width / 8 * 8 - 4);
      EXPECT_LT(p.y, f.image_size.height / 8 * 8 - 4);
    }
  }
}

TEST(SuperPointGolden, DenseIntermediatesMatchReference) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  const std::filesystem::path id = dir / "tum_1341847981.726650";
  SuperPoint sp(GoldenOptions(dir, 1024));
  // Preprocessing: u8 / 255 in float32 is bit-exact with the reference tensor.
  NpyArray f32 = ReadNpy(id / "input_f32.npy");
  ASSERT_GE(f32.shape.size(), 2u);
  cv::Mat input(static_cast<int>(f32.shape[f32.shape.size() - 2]), static_cast<int>(f32.shape.back()), CV_32F);
  std::vector<float> values = f32.Values<float>();
  std::memcpy(input.data, values.data(), values.size() * sizeof(float));
  cv::Mat u8 = ReadU8Image(id / "input_u8.npy");
  for (int y = 0; y < u8.rows; ++y)
    for (int x = 0; x < u8.cols; ++x) ASSERT_EQ(static_cast<float>(u8.at<uint8_t>(y, x)) / 255.f, input.at<float>(y, x));

  SuperPointDense dense;
  Features f = sp.ExtractFromFloat(input, &dense);
  EXPECT_EQ(f.size(), 1024u);
  const std::pair<const FloatArray*, const char*> checks[] = {
      {&dense.encoder_out, "dense_encoder_out_128xHc_xWc.npy"},
      {&dense.scores_before_nms, "dense_scores_before_nms_HxW.npy"},
      {&dense.descriptors, "dense_descriptors_256xHc_xWc.npy"}};
  for (const auto& [ours, file] : checks) {
    NpyArray ref = ReadNpy(id / file);
    EXPECT_EQ(ours->shape, ref.shape) << file;
    std::vector<float> r = ref.Values<float>();
    float scale = 0;
    for (float v : r) scale = std::max(scale, std::abs(v));
    const double err = MaxAbsDiff(ours->values, r);
    std::cout << file << ": max |err| " << err << " (max |value| " << scale << ")\n";
    EXPECT_LE(err, 1e-5 * std::max(1.f, scale)) << file;
  }
}

TEST(SuperPoint, ResizeMapsKeypointsBackToTheCallersPixels) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  SuperPointOptions o = GoldenOptions(dir, 300);
  cv::Mat image = ReadU8Image(dir / "tum_1341847981.726650" / "input_u8.npy");
  SuperPoint native(o);
  o.resize_width_px = 320;
  o.resize_height_px = 240;
  SuperPoint half(o);
  Features f = half.Extract(image);
  ASSERT_GT(f.size(), 100u);
  EXPECT_EQ(f.image_size, image.size());
  for (const cv::Point2f& p : f.keypoints_px) {
    // Integer pixels of the 320x240 grid map to x = 2 u + 0.5.
    EXPECT_NEAR(std::fmod(p.x - 0.5f, 2.f), 0.f, 1e-4);
    EXPECT_LT(p.x, 640);
    EXPECT_LT(p.y, 480);
  }
}

TEST(SuperPoint, TinyAndBlankImagesGiveNoKeypoints) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  SuperPoint sp(GoldenOptions(dir, 1024));
  for (cv::Size size : {cv::Size(0, 0), cv::Size(5, 5), cv::Size(7, 100), cv::Size(100, 7)}) {
    Features f = sp.Extract(cv::Mat(size, CV_8UC1, cv::Scalar(0)));
    EXPECT_EQ(f.size(), 0u) << size;
    EXPECT_EQ(f.descriptors.rows, 0);
    EXPECT_EQ(f.descriptors.cols, 256);
  }
  // 8x8 is the smallest image with a score map; all of it is within the border.
  EXPECT_EQ(sp.Extract(cv::Mat(8, 8, CV_8UC1, cv::Scalar(128))).size(), 0u);
  EXPECT_THROW(sp.Extract(cv::Mat(16, 16, CV_32FC1)), Error);
}

std::string ErrorOf(const SuperPointOptions& o) {
  return testing::ErrorOf([&] { SuperPoint sp(o); });
}

TEST(SuperPointWeights, BadFilesGiveClearErrors) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  testing::TempDir tmp;
  SuperPointOptions o;
  o.weights_path = (tmp / "superpoint_v1.pth").string();
  std::string e = ErrorOf(o);
  EXPECT_NE(e.find(o.weights_path), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  EXPECT_NE(e.find("SuperGluePretrainedNetwork"), std::string::npos) << e;
  EXPECT_NE(e.find("non-commercial"), std::string::npos) << e;

  const std::string good = ReadFileBytes(dir / "superpoint_random_seed0.pth", "weights");
  WriteFileAtomic(tmp / "truncated.pth", good.substr(0, good.size() - 100000));
  o.weights_path = (tmp / "truncated.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("truncated.pth"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  WriteFileAtomic(tmp / "foreign.pth", std::string(4096, '\x42'));
  o.weights_path = (tmp / "foreign.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("not a PyTorch checkpoint"), std::string::npos) << e;

  StateDict sd = LoadStateDict(dir / "superpoint_random_seed0.pth", "weights");
  sd["conv1a.weight"] = {{64, 3, 3, 3}, std::vector<float>(64 * 27, 0.f)};  // an RGB first layer
  sd.erase("convDb.bias");
  SaveStateDict(tmp / "shapes.pth", sd);
  o.weights_path = (tmp / "shapes.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("missing key(s): convDb.bias"), std::string::npos) << e;
  EXPECT_NE(e.find("conv1a.weight is 64x3x3x3, expected 64x1x3x3"), std::string::npos) << e;

  o.weights_path = (dir / ".." / "golden_lightglue" / "lightglue_random_seed0.pth").string();
  e = ErrorOf(o);
  EXPECT_NE(e.find("24 missing key(s)"), std::string::npos) << e;
}

TEST(SuperPointOptionsJson, RoundTripsAndRejectsNonsense) {
  SuperPointOptions o;
  o.weights_path = "/w/sp.pth";
  o.max_keypoints = 512;
  o.resize_width_px = 640;
  o.resize_height_px = 480;
  o.channels_last = false;
  o.onednn_layout = false;
  SuperPointOptions back = SuperPointOptionsFromJson(ToJson(o), "test");
  EXPECT_EQ(ToJson(back), ToJson(o));
  nlohmann::json j = ToJson(o);
  j["max_keypoints"] = 0;
  EXPECT_THROW(SuperPointOptionsFromJson(j, "test"), Error);
  j = ToJson(o);
  j["resize_height_px"] = -1;
  EXPECT_THROW(SuperPointOptionsFromJson(j, "test"), Error);
  j = ToJson(o);
  j["nms_radius"] = 4;  // a typo is an error, not a silent default
  EXPECT_THROW(SuperPointOptionsFromJson(j, "test"), Error);
}

}  // namespace
}  // namespace egonav::features
