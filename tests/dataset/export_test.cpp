// Exporters on a real video (MJPEG written here, decoded through
// video::OpenFrameSource) and real HDF5 files, re-read with the HDF5 C API.
#include <hdf5.h>

#include <array>
#include <atomic>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/dataset/actions_csv.h"
#include "core/dataset/export_common.h"
#include "core/dataset/export_folder.h"
#include "core/dataset/export_hdf5.h"
#include "core/dataset/export_tum.h"
#include "core/geometry/tum.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"
#include "dataset_fixtures.h"
#include "tests/test_support.h"

namespace egonav::dataset {
namespace {
namespace fs = std::filesystem;
using testing::GrayLevel;
using testing::PatchMean;

constexpr int kFrames = 90;  // 1.5 s at 60 fps; ep000 = [0, 60), ep001 = [60, 90)

class ExportTest : public ::testing::Test {
 protected:
  // One encoded video for the whole suite (encoding dominates the run time).
  static void SetUpTestSuite() {
    video_dir_ = new ::egonav::testing::TempDir;
    testing::MakeVideo(*video_dir_ / "walk.avi", kFrames, 60.0);
  }
  static void TearDownTestSuite() {
    delete video_dir_;
    video_dir_ = nullptr;
  }
  void SetUp() override {
    video_ = dir_ / "walk.avi";
    fs::create_symlink(*video_dir_ / "walk.avi", video_);
    session_ = testing::MakeSession(kFrames, 60.0);
    session_.source.path = video_.string();
    for (auto& f : session_.frames) f.t_s = f.index / 60.0;  // the video's timestamps
  }
  std::unique_ptr<video::FrameSource> Open() { return video::OpenFrameSource(video_); }
  size_t Entries(const fs::path& d) {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
    return n;
  }

  static ::egonav::testing::TempDir* video_dir_;
  ::egonav::testing::TempDir dir_;
  fs::path video_;
  Session session_;
};

::egonav::testing::TempDir* ExportTest::video_dir_ = nullptr;

// ---- HDF5 inspection with the plain C API ----------------------------------

struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

std::vector<hsize_t> ShapeOf(hid_t file, const char* name) {
  H5 d{H5Dopen2(file, name, H5P_DEFAULT), H5Dclose};
  EXPECT_GE(d.id, 0) << name;
  H5 space{H5Dget_space(d), H5Sclose};
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

bool TypeIs(hid_t file, const char* name, hid_t expected) {
  H5 d{H5Dopen2(file, name, H5P_DEFAULT), H5Dclose};
  H5 t{H5Dget_type(d), H5Tclose};
  return H5Tequal(t, expected) > 0;
}

std::vector<double> Doubles(hid_t file, const char* name, size_t n) {
  H5 d{H5Dopen2(file, name, H5P_DEFAULT), H5Dclose};
  std::vector<double> v(n);
  EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  return v;
}

TEST_F(ExportTest, AlohaEpisodesHaveTheRobotLayoutAndTheFinalLabels) {
  auto source = Open();
  std::vector<std::pair<int64_t, int64_t>> progress_seen;
  Progress progress{[&](std::string_view, int64_t done, int64_t total) { progress_seen.emplace_back(done, total); }};
  std::vector<fs::path> files = ExportAloha(session_, *source, dir_ / "aloha", {}, progress);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], fs::absolute(dir_ / "aloha" / "episode_0.hdf5"));
  EXPECT_EQ(Entries(dir_ / "aloha"), 2u);
  EXPECT_EQ(Entries(dir_.path()), 2u);  // walk.avi + aloha: no staging left
  ASSERT_FALSE(progress_seen.empty());
  EXPECT_EQ(progress_seen.back(), (std::pair<int64_t, int64_t>{45, 45}));  // 30 + 15 samples

  const std::vector<motion::Action> final_actions = session_.FinalActions();
  const struct { int64_t begin; hsize_t samples; } expected[] = {{0, 30}, {60, 15}};
  for (int ep = 0; ep < 2; ++ep) {
    SCOPED_TRACE("episode " + std::to_string(ep));
    H5 file{H5Fopen(files[ep].c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(file.id, 0);
    const hsize_t T = expected[ep].samples;
    EXPECT_EQ(ShapeOf(file, "/observations/images/cam_high"), (std::vector<hsize_t>{T, 480, 640, 3}));
    EXPECT_TRUE(TypeIs(file, "/observations/images/cam_high", H5T_STD_U8LE));
    for (const char* name : {"/action", "/observations/qpos", "/observations/qvel", "/observations/effort"}) {
      EXPECT_EQ(ShapeOf(file, name), (std::vector<hsize_t>{T, 14})) << name;
      EXPECT_TRUE(TypeIs(file, name, H5T_IEEE_F64LE)) << name;
      for (double v : Doubles(file, name, T * 14)) ASSERT_EQ(v, 0.0) << name;  // arms at rest (zeros)
    }
    EXPECT_EQ(ShapeOf(file, "/base_action"), (std::vector<hsize_t>{T, 2}));
    EXPECT_TRUE(TypeIs(file, "/base_action", H5T_IEEE_F64LE));
    {  // one chunk per frame
      H5 d{H5Dopen2(file, "/observations/images/cam_high", H5P_DEFAULT), H5Dclose};
      H5 plist{H5Dget_create_plist(d), H5Pclose};
      hsize_t chunk[4] = {};
      ASSERT_EQ(H5Pget_chunk(plist, 4, chunk), 4);
      EXPECT_EQ(chunk[0], 1u);
      EXPECT_EQ(chunk[1], 480u);
    }
    // 30 Hz from 60 fps: sample i is source frame begin + 2i; base_action from the final labels
    // with the session's speeds (0.25 m/s, 0.5 rad/s).
    std::vector<double> base = Doubles(file, "/base_action", T * 2);
    H5 frames_ds{H5Dopen2(file, "/egonav/source_frame", H5P_DEFAULT), H5Dclose};
    std::vector<int64_t> source_frame(T);
    H5Dread(frames_ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, source_frame.data());
    for (hsize_t i = 0; i < T; ++i) {
      const int64_t frame = expected[ep].begin + 2 * static_cast<int64_t>(i);
      ASSERT_EQ(source_frame[i], frame);
      const motion::Action a = final_actions[frame];
      EXPECT_EQ(base[2 * i], static_cast<int>(a.linear) * 0.25) << "sample " << i;
      EXPECT_EQ(base[2 * i + 1], static_cast<int>(a.angular) * 0.5) << "sample " << i;
    }
    if (ep == 0) {  // frame 40 lies in the backward_right correction
      EXPECT_EQ(base[2 * 20], -0.25);
      EXPECT_EQ(base[2 * 20 + 1], -0.5);
      EXPECT_EQ(base[2 * 0], 0.25);
    }
    // Root attributes: sim == False as an h5py-style bool enum, instruction as a string.
    {
      H5 attr{H5Aopen(file, "sim", H5P_DEFAULT), H5Aclose};
      H5 type{H5Aget_type(attr), H5Tclose};
      ASSERT_EQ(H5Tget_class(type), H5T_ENUM);
      int8_t value = 7;
      H5 mem{H5Tget_native_type(type, H5T_DIR_ASCEND), H5Tclose};
      ASSERT_GE(H5Aread(attr, mem, &value), 0);
      EXPECT_EQ(value, 0);
      char name[16] = {};
      ASSERT_GE(H5Tenum_nameof(type, &value, name, sizeof(name)), 0);
      EXPECT_STREQ(name, "FALSE");
    }
    {
      H5 attr{H5Aopen(file, "instruction", H5P_DEFAULT), H5Aclose};
      H5 type{H5Aget_type(attr), H5Tclose};
      ASSERT_TRUE(H5Tis_variable_str(type) > 0);
      char* text = nullptr;
      H5 mem{H5Tcopy(H5T_C_S1), H5Tclose};
      H5Tset_size(mem, H5T_VARIABLE);
      ASSERT_GE(H5Aread(attr, mem, &text), 0);
      EXPECT_EQ(std::string(text), session_.episodes[ep].instruction);
      H5free_memory(text);
    }
    EXPECT_GT(H5Aexists(file, "egonav_provenance"), 0);
    {
      // The images' camera: the 16:9 source's centre 4:3 at 640x480.
      H5 attr{H5Aopen(file, "egonav_provenance", H5P_DEFAULT), H5Aclose};
      char* text = nullptr;
      H5 mem{H5Tcopy(H5T_C_S1), H5Tclose};
      H5Tset_size(mem, H5T_VARIABLE);
      ASSERT_GE(H5Aread(attr, mem, &text), 0);
      const nlohmann::json provenance = nlohmann::json::parse(text);
      H5free_memory(text);
      EXPECT_EQ(provenance["image_camera"]["width"], 640);
      EXPECT_EQ(provenance["image_camera"]["height"], 480);
      EXPECT_NEAR(provenance["image_camera"]["cx"].get<double>(), 319.5, 1e-9);
      EXPECT_NEAR(provenance["image_camera"]["cy"].get<double>(), 239.5, 1e-9);
      EXPECT_NEAR(provenance["image_camera"]["fy"].get<double>(), session_.camera.fy * 480.0 / 360.0, 1e-9);
    }
  }

  // The reader sees the same, and the images are the right source frames, centre-cropped.
  AlohaEpisode e = ReadAlohaEpisode(files[0]);
  EXPECT_EQ(e.num_samples, 30);
  EXPECT_FALSE(e.sim);
  EXPECT_FALSE(e.compressed);
  EXPECT_EQ(e.cameras, std::vector<std::string>{"cam_high"});
  EXPECT_EQ(e.instruction, "Move to find a red apple in the room.");
  EXPECT_EQ(e.base_action[20], (std::array<double, 2>{-0.25, -0.5}));
  for (int sample : {0, 7, 29}) {
    cv::Mat rgb = ReadAlohaImage(files[0], sample);
    ASSERT_EQ(rgb.size(), cv::Size(640, 480));
    const double g = GrayLevel(2 * sample);
    cv::Scalar centre = PatchMean(rgb, 320, 240);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], g, 1.5) << "sample " << sample;
    // The red side bands (source x < 150, >= 1130) are cropped away (crop keeps
    // x in [160, 1120)); the green bands at source x 170..200 and 1080..1110 land
    // at output x 6.7..26.7 and 613.3..633.3 (scale 2/3).
    for (int x : {1, 638}) {
      cv::Scalar edge = PatchMean(rgb, x, 240, 1);
      EXPECT_NEAR(edge[0], edge[1], 20) << "x " << x;  // gray, not red
      EXPECT_NEAR(edge[0], g, 20) << "x " << x;
    }
    for (int x : {16, 623}) {
      cv::Scalar band = PatchMean(rgb, x, 240, 1);
      EXPECT_LT(band[0], 60) << "x " << x;   // R low
      EXPECT_GT(band[1], 150) << "x " << x;  // G high: the green band
    }
    cv::Scalar inner = PatchMean(rgb, 40, 240, 1);  // source x 220: gray
    EXPECT_NEAR(inner[0], g, 4);
    EXPECT_NEAR(inner[1], g, 4);
  }
}

// The images are gzip-compressed per frame by default, as h5py's
// compression="gzip" stores them: any HDF5 reader gets the same pixels back.
TEST_F(ExportTest, AlohaImagesAreGzippedWithoutLoss) {
  AlohaExportOptions raw;
  raw.image_gzip_level = 0;
  raw.episode_ids = {"ep001"};
  AlohaExportOptions gzipped = raw;
  gzipped.image_gzip_level = AlohaExportOptions{}.image_gzip_level;
  ASSERT_EQ(gzipped.image_gzip_level, 1);
  auto source = Open();
  const fs::path raw_file = ExportAloha(session_, *source, dir_ / "raw", raw).at(0);
  source = Open();
  const fs::path gzip_file = ExportAloha(session_, *source, dir_ / "gzip", gzipped).at(0);

  EXPECT_EQ(ReadAlohaEpisode(raw_file).image_gzip_level, 0);
  EXPECT_EQ(ReadAlohaEpisode(gzip_file).image_gzip_level, 1);
  {  // What another reader sees: the deflate filter on the image dataset, one frame per chunk.
    H5 file{H5Fopen(gzip_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    H5 images{H5Dopen2(file, "/observations/images/cam_high", H5P_DEFAULT), H5Dclose};
    H5 dcpl{H5Dget_create_plist(images), H5Pclose};
    ASSERT_EQ(H5Pget_nfilters(dcpl), 1);
    unsigned flags = 0, level = 0;
    size_t count = 1;
    EXPECT_EQ(H5Pget_filter2(dcpl, 0, &flags, &count, &level, 0, nullptr, nullptr), H5Z_FILTER_DEFLATE);
    EXPECT_EQ(level, 1u);
    hsize_t chunk[4] = {};
    ASSERT_EQ(H5Pget_chunk(dcpl, 4, chunk), 4);
    EXPECT_EQ(chunk[0], 1u);
    EXPECT_EQ(chunk[1], 480u);
  }
  // Flat gray frames compress to a sliver of their 15 x 921,600 bytes.
  EXPECT_LT(fs::file_size(gzip_file) * 10, fs::file_size(raw_file));
  for (int sample : {0, 6, 14})
    EXPECT_EQ(cv::norm(ReadAlohaImage(raw_file, sample), ReadAlohaImage(gzip_file, sample), cv::NORM_INF), 0)
        << "sample " << sample;

  AlohaExportOptions bad;
  bad.image_gzip_level = 10;
  try {
    bad.Check();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'image_gzip_level' must be 0 (uncompressed) to 9"),
              std::string::npos)
        << e.what();
  }
}

// `word` as one shell word.
std::string ShellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// What robot-learning code sees: Debian's h5py (third_party/debian-packages.txt)
// reads the episode as a training loader does, one timestep's image at a time.
// `-I`: Debian's own packages, whatever PYTHONPATH or ~/.local hold.
nlohmann::json ReadWithH5py(const fs::path& file, const std::vector<int>& samples, const fs::path& scratch) {
  const fs::path script = ::egonav::testing::SourceDir() / "tests" / "dataset" / "read_aloha_h5py.py";
  std::string command = "/usr/bin/python3 -I " + ShellQuoted(script.string()) + " " + ShellQuoted(file.string());
  for (int t : samples) command += " " + std::to_string(t);
  const fs::path errors = scratch / "h5py_stderr.txt";
  command += " 2>" + ShellQuoted(errors.string());
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return nullptr;
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = ::pclose(pipe);
  const std::string stderr_text = ReadFileBytes(errors, "h5py stderr");
  if (status != 0) {
    ADD_FAILURE() << command << " failed (python3-h5py missing? run third_party/install-deps.sh):\n"
                  << out << stderr_text;
    return nullptr;
  }
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "h5py reader printed no JSON (" << e.what() << "):\n" << out << stderr_text;
    return nullptr;
  }
}

TEST_F(ExportTest, H5pyReadsTheEpisodeAsTrainingCodeDoes) {
  for (int level : {1, 0}) {
    SCOPED_TRACE("gzip level " + std::to_string(level));
    AlohaExportOptions options;
    options.image_gzip_level = level;
    options.episode_ids = {"ep000"};
    auto source = Open();
    const fs::path file = ExportAloha(session_, *source, dir_ / ("l" + std::to_string(level)), options).at(0);
    const AlohaEpisode ours = ReadAlohaEpisode(file);
    const std::vector<int> samples{0, 7, 29};
    const nlohmann::json got = ReadWithH5py(file, samples, dir_.path());
    ASSERT_TRUE(got.is_object());
    EXPECT_EQ(got["sim"], false);
    // h5py maps the enum {FALSE, TRUE} to numpy's bool ("bool_"; "bool" from numpy 2).
    EXPECT_TRUE(got["sim_type"] == "bool_" || got["sim_type"] == "bool") << got["sim_type"];
    EXPECT_EQ(got["compress"], false);
    EXPECT_EQ(got["instruction"], "Move to find a red apple in the room.");
    EXPECT_EQ(got["episode_id"], "ep000");
    EXPECT_EQ(got["episode_len"], 30);
    EXPECT_EQ(got["action_shape"], nlohmann::json::array({30, 14}));
    EXPECT_EQ(got["qpos_shape"], nlohmann::json::array({30, 14}));
    EXPECT_EQ(got["qvel_shape"], nlohmann::json::array({30, 14}));
    using Rows = std::vector<std::array<double, 2>>;
    EXPECT_EQ(got["base_action"].get<Rows>(), ours.base_action);
    EXPECT_EQ(got["images_shape"], nlohmann::json::array({30, 480, 640, 3}));
    EXPECT_EQ(got["images_dtype"], "uint8");
    EXPECT_EQ(got["images_chunks"], nlohmann::json::array({1, 480, 640, 3}));
    EXPECT_EQ(got["images_compression"], level > 0 ? nlohmann::json("gzip") : nlohmann::json());
    EXPECT_EQ(got["cameras"], nlohmann::json::array({"cam_high"}));
    // Each timestep's prompt: the episode's two prompt spans, 15 samples each.
    EXPECT_EQ(got["prompts"].get<std::vector<std::string>>(), ours.prompts);
    std::vector<std::string> expected(15, "walk forward");
    expected.resize(30, "turn left");
    EXPECT_EQ(ours.prompts, expected);
    for (int t : samples) {
      const cv::Mat rgb = ReadAlohaImage(file, t);
      const nlohmann::json& image = got["images"][std::to_string(t)];
      EXPECT_EQ(image["shape"], nlohmann::json::array({480, 640, 3}));
      EXPECT_EQ(image["byte_sum"].get<uint64_t>(), static_cast<uint64_t>(cv::sum(rgb.reshape(1))[0])) << t;
      const cv::Vec3b centre = rgb.at<cv::Vec3b>(240, 320);
      EXPECT_EQ(image["centre_rgb"], nlohmann::json::array({centre[0], centre[1], centre[2]})) << t;
    }
  }
}

TEST_F(ExportTest, AlohaReaderNamesFileAndMissingDataset) {
  const fs::path path = dir_ / "partial.hdf5";
  {
    H5 file{H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    hsize_t dims[2] = {3, 14};
    H5 space{H5Screate_simple(2, dims, nullptr), H5Sclose};
    H5 d{H5Dcreate2(file, "/action", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  }
  try {
    ReadAlohaEpisode(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing dataset '/base_action'"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "text.hdf5") << "not hdf5";
  EXPECT_THROW(ReadAlohaEpisode(dir_ / "text.hdf5"), Error);
  EXPECT_THROW(ReadAlohaEpisode(dir_ / "none.hdf5"), Error);
}

// A file as a robot's recorder (h5py) writes it: the instruction a
// fixed-length NULLPAD string (np.bytes_), images of another element type.
TEST_F(ExportTest, AlohaReaderKeepsFixedLengthStringsAndRefusesNonByteImages) {
  const fs::path path = dir_ / "robot.hdf5";
  {
    H5 file{H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    auto dataset = [&](const char* name, hid_t type, std::vector<hsize_t> dims) {
      H5 lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
      H5Pset_create_intermediate_group(lcpl, 1);
      H5 space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
      H5 d{H5Dcreate2(file, name, type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
      size_t n = 1;
      for (hsize_t v : dims) n *= v;
      std::vector<float> zeros(n, 0.5f);
      EXPECT_GE(H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()), 0) << name;
    };
    dataset("/base_action", H5T_IEEE_F64LE, {3, 2});
    dataset("/action", H5T_IEEE_F64LE, {3, 14});
    dataset("/observations/qpos", H5T_IEEE_F64LE, {3, 14});
    dataset("/observations/images/cam_high", H5T_IEEE_F32LE, {3, 4, 6, 3});
    H5 type{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(type, 7);
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    H5 scalar{H5Screate(H5S_SCALAR), H5Sclose};
    H5 attr{H5Acreate2(file, "instruction", type, scalar, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
    ASSERT_GE(H5Awrite(attr, type, "go left"), 0);
  }
  const AlohaEpisode e = ReadAlohaEpisode(path);
  EXPECT_EQ(e.instruction, "go left") << "the last byte had been dropped: 'go lef'";
  EXPECT_EQ(AlohaArmPose(path), std::vector<double>(14, 0.5)) << "the robot's first qpos row";
  EXPECT_EQ(e.egonav_episode_id, "");
  const std::string refused = ::egonav::testing::ErrorOf([&] { ReadAlohaImage(path, 0); });
  EXPECT_NE(refused.find("does not hold 8-bit images (uint8)"), std::string::npos) << refused;
}

TEST_F(ExportTest, ExistingOutputIsRefusedUnlessOverwrite) {
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "episode_0.hdf5") << "old";
  std::ofstream(dir_ / "out" / "notes.txt") << "mine";
  auto source = Open();
  try {
    ExportAloha(session_, *source, dir_ / "out");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "episode_0.hdf5", "t"), "old");
  AlohaExportOptions options;
  options.overwrite = true;
  options.episode_ids = {"ep001"};
  source = Open();
  ExportAloha(session_, *source, dir_ / "out", options);
  // ep001 is the session's second episode: its own file, episode_1 (it had
  // replaced episode_0, ep000's, being first in the selection).
  EXPECT_EQ(ReadAlohaEpisode(dir_ / "out" / "episode_1.hdf5").num_samples, 15);
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "episode_0.hdf5", "t"), "old");
  EXPECT_EQ(ReadFileBytes(dir_ / "out" / "notes.txt", "t"), "mine");  // left alone
  EXPECT_EQ(Entries(dir_.path()), 2u);
}

TEST_F(ExportTest, FailuresAndCancellationLeaveNothing) {
  // Cancelled half way. Meanwhile no file anywhere is named *.hdf5: loaders
  // that walk every folder (ACT's find_all_hdf5) had found the half-written
  // one a killed export leaves in its staging folder.
  std::atomic<bool> cancel{false};
  int hdf5_files_while_writing = 0, unfinished_files = 0;
  Progress progress{[&](std::string_view, int64_t done, int64_t) {
                      if (done != 20) return;
                      for (const auto& entry : fs::recursive_directory_iterator(dir_.path())) {
                        hdf5_files_while_writing += entry.path().extension() == ".hdf5";
                        unfinished_files += entry.path().extension() == StagedOutput::kUnfinishedSuffix;
                      }
                      cancel = true;
                    },
                    &cancel};
  auto source = Open();
  EXPECT_THROW(ExportAloha(session_, *source, dir_ / "a", {}, progress), Cancelled);
  EXPECT_EQ(hdf5_files_while_writing, 0);
  EXPECT_EQ(unfinished_files, 1);
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  EXPECT_EQ(Entries(dir_.path()), 1u);
  // The video is shorter than the session: error naming the video, nothing written.
  Session longer = testing::MakeSession(120, 60.0);
  source = Open();
  try {
    ExportFolder(longer, *source, dir_ / "f");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk.avi"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "f"));
  EXPECT_EQ(Entries(dir_.path()), 1u);
  // An episode without instruction, bad options, unknown episode.
  Session s = session_;
  s.episodes[1].instruction.clear();
  source = Open();
  EXPECT_THROW(ExportAloha(s, *source, dir_ / "a"), Error);
  // The open format trains the same policy: the same rule, the same words.
  try {
    ExportFolder(s, *source, dir_ / "f");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("folder export: " + s.episodes[1].id + ": episode has no instruction", 0),
              0u)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "f"));
  // All the episodes without one are named in one go.
  s.episodes[0].instruction = " ";
  try {
    ExportFolder(s, *source, dir_ / "f");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("folder export: " + s.episodes[0].id + ", " + s.episodes[1].id +
                                              ": episodes have no instruction", 0),
              0u)
        << e.what();
  }
  AlohaExportOptions bad;
  bad.arm_rest_qpos.resize(7);
  EXPECT_THROW(ExportAloha(session_, *source, dir_ / "a", bad), Error);
  bad = {};
  bad.episode_ids = {"ep009"};
  EXPECT_THROW(ExportAloha(session_, *source, dir_ / "a", bad), Error);
  // Output path is a file.
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THROW(ExportAloha(session_, *source, dir_ / "file"), Error);
  EXPECT_EQ(Entries(dir_.path()), 2u);
}

// Human episodes hold the arms where the robot's do (--arm-rest-from), in the
// camera the robot's policy reads (--hdf5-camera).
TEST_F(ExportTest, ArmsHoldTheRobotsPoseInItsCamera) {
  AlohaExportOptions options;
  for (int j = 0; j < kAlohaJointCount; ++j) options.arm_rest_qpos[j] = 0.1 * j - 0.3;
  options.camera_name = "cam_front";
  options.episode_ids = {"ep001"};
  auto source = Open();
  const fs::path file = ExportAloha(session_, *source, dir_ / "arms", options).at(0);
  const AlohaEpisode e = ReadAlohaEpisode(file, "cam_front");
  EXPECT_EQ(e.cameras, std::vector<std::string>{"cam_front"});
  for (int64_t t : {int64_t{0}, e.num_samples - 1})
    for (int j = 0; j < kAlohaJointCount; ++j) {
      EXPECT_EQ(e.qpos[t * kAlohaJointCount + j], options.arm_rest_qpos[j]);
      EXPECT_EQ(e.action[t * kAlohaJointCount + j], options.arm_rest_qpos[j]);
    }
  EXPECT_EQ(AlohaArmPose(file), options.arm_rest_qpos);
}

TEST_F(ExportTest, AlohaOptionsJsonRoundTrip) {
  AlohaExportOptions o;
  o.rate_hz = 15;
  o.arm_rest_qpos[3] = 0.5;
  o.episode_ids = {"ep001"};
  EXPECT_EQ(ToJson(AlohaExportOptionsFromJson(ToJson(o), "mem")), ToJson(o));
  EXPECT_THROW(AlohaExportOptionsFromJson({{"rate_hz", 0}}, "mem"), Error);
  EXPECT_THROW(AlohaExportOptionsFromJson({{"rate", 1}}, "mem"), Error);
  FolderExportOptions f;
  f.jpeg_quality = 80;
  EXPECT_EQ(ToJson(FolderExportOptionsFromJson(ToJson(f), "mem")), ToJson(f));
  EXPECT_THROW(FolderExportOptionsFromJson({{"jpeg_quality", 0}}, "mem"), Error);
}

TEST_F(ExportTest, FolderFormat) {
  auto source = Open();
  FolderExportOptions options;  // 30 Hz, 640 wide
  std::vector<fs::path> dirs = ExportFolder(session_, *source, dir_ / "folder", options);
  ASSERT_EQ(dirs.size(), 2u);
  const fs::path ep = dir_ / "folder" / "ep000";
  std::vector<ActionRow> rows = ReadActionsCsv(ep / "actions.csv");
  ASSERT_EQ(rows.size(), 30u);
  const auto final_actions = session_.FinalActions();
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].frame, static_cast<int64_t>(i));
    EXPECT_NEAR(rows[i].t_s, i / 30.0, 1e-6);
    EXPECT_EQ(rows[i].action, final_actions[2 * i]);
    EXPECT_EQ(rows[i].source, (2 * i >= 40 && 2 * i < 50) ? "manual" : "automatic") << i;
    EXPECT_DOUBLE_EQ(rows[i].linear_m_s, static_cast<int>(rows[i].action.linear) * 0.25);
  }
  nlohmann::json meta = ReadJsonFile(ep / "episode.json", "t");
  EXPECT_EQ(meta["format"], "egonav-folder");
  EXPECT_EQ(meta["num_samples"], 30);
  EXPECT_EQ(meta["rate_hz"], 30.0);
  EXPECT_EQ(meta["episode"]["instruction"], session_.episodes[0].instruction);
  EXPECT_EQ(meta["episode"]["tags"]["fruit"], "red apple");
  EXPECT_EQ(meta["episode"]["prompts"][1]["sample_range"], nlohmann::json({15, 30}));
  EXPECT_EQ(meta["samples"]["source_frame"][29], 58);
  EXPECT_EQ(meta["provenance"]["motion"]["name"], "test-preset");
  EXPECT_EQ(meta["image"]["height"], 360);
  // The frames' own camera: the source at 640 px wide is VO's here.
  EXPECT_NEAR(meta["image"]["camera"]["fx"].get<double>(), session_.camera.fx, 1e-9);
  EXPECT_NEAR(meta["image"]["camera"]["cx"].get<double>(), session_.camera.cx, 1e-9);
  EXPECT_EQ(meta["provenance"]["image_camera"], meta["image"]["camera"]);
  size_t jpgs = Entries(ep / "frames");
  EXPECT_EQ(jpgs, 30u);
  cv::Mat last = cv::imread((ep / "frames" / "000029.jpg").string());
  ASSERT_EQ(last.size(), cv::Size(640, 360));
  EXPECT_NEAR(PatchMean(last, 320, 180)[1], GrayLevel(58), 2.0);
  EXPECT_EQ(ReadActionsCsv(dir_ / "folder" / "ep001" / "actions.csv").size(), 15u);
}

// An episode's files do not depend on whether the folder was overwritten or
// which other episodes were exported with it (the studio's and the CLI's
// exports are compared byte for byte).
TEST_F(ExportTest, EpisodeBytesDoNotDependOnOverwriteOrSelection) {
  auto source = Open();
  ExportFolder(session_, *source, dir_ / "all", FolderExportOptions{});
  FolderExportOptions again;
  again.overwrite = true;
  again.episode_ids = {"ep001"};
  source = Open();
  ExportFolder(session_, *source, dir_ / "one", again);
  EXPECT_EQ(ReadFileBytes(dir_ / "one" / "ep001" / "episode.json", "t"),
            ReadFileBytes(dir_ / "all" / "ep001" / "episode.json", "t"));
  AlohaExportOptions aloha;
  source = Open();
  ExportAloha(session_, *source, dir_ / "h_all", aloha);
  aloha.overwrite = true;
  aloha.episode_ids = {"ep001"};
  source = Open();
  ExportAloha(session_, *source, dir_ / "h_one", aloha);
  EXPECT_EQ(ReadFileBytes(dir_ / "h_one" / "episode_1.hdf5", "t"),
            ReadFileBytes(dir_ / "h_all" / "episode_1.hdf5", "t"));
}

TEST_F(ExportTest, TumTrajectory) {
  ExportTum(session_, "ep001", dir_ / "ep001.tum");
  std::vector<geometry::TimedPose> poses = geometry::ReadTum(dir_ / "ep001.tum");
  ASSERT_EQ(poses.size(), 30u);
  EXPECT_NEAR(poses[0].t_s, 1.0, 1e-6);
  EXPECT_LT((poses[5].world_from_cam.translation() - session_.frames[65].world_from_cam.translation()).norm(), 1e-8);
  EXPECT_LT((poses[5].world_from_cam.rotation() - session_.frames[65].world_from_cam.rotation()).norm(), 1e-8);
  EXPECT_THROW(ExportTum(session_, "ep001", dir_ / "ep001.tum"), Error);  // exists
  ExportTum(session_, "ep000", dir_ / "ep001.tum", /*overwrite=*/true);
  EXPECT_EQ(geometry::ReadTum(dir_ / "ep001.tum").size(), 60u);
  EXPECT_THROW(ExportTum(session_, "nope", dir_ / "x.tum"), Error);
  // A trajectory that fails the check after writing (time going back) takes
  // neither a new file's name nor the place of the file there.
  Session backwards = session_;
  backwards.frames[70].t_s = 100.0;
  const std::string before = ReadFileBytes(dir_ / "ep001.tum", "t");
  EXPECT_THROW(ExportTum(backwards, "ep001", dir_ / "new.tum"), Error);
  EXPECT_FALSE(fs::exists(dir_ / "new.tum"));
  EXPECT_THROW(ExportTum(backwards, "ep001", dir_ / "ep001.tum", /*overwrite=*/true), Error);
  EXPECT_EQ(ReadFileBytes(dir_ / "ep001.tum", "t"), before);
  EXPECT_EQ(Entries(dir_.path()), 2u) << "walk.avi and ep001.tum only";
}

TEST(PlanSamples, NearestFrameRule) {
  Session s = testing::MakeSession(100, 60.0);
  for (auto& f : s.frames) f.t_s = f.index / 60.0;
  Episode e;
  e.id = "e";
  e.range = {10, 70};
  std::vector<EpisodeSample> samples = PlanSamples(s, e, 25.0);  // 60 -> 25 Hz
  ASSERT_EQ(samples.size(), 25u);  // t0 = 1/6 s, last frame 69/60: i/25 <= 59/60
  for (size_t i = 0; i < samples.size(); ++i) {
    const double target = 10 / 60.0 + i / 25.0;
    EXPECT_EQ(samples[i].frame, 10 + std::lround(target * 60 - 10 + -1e-9)) << i;  // ties go to the earlier frame
  }
  EXPECT_EQ(PlanSamples(s, e, 0).size(), 60u);
  EXPECT_EQ(PlanSamples(s, e, 120).size(), 119u);  // upsampling repeats frames
  // Twice the video's rate writes each frame twice, also when the session's
  // rate is off in its last bits (30.000000000000107 had given 0 0 1 2 2 2 3 3).
  for (double fps : {30.0, 30.000000000000107}) {
    Session thirty = testing::MakeSession(40, fps);
    for (auto& f : thirty.frames) f.t_s = f.index / fps;
    Episode all;
    all.id = "all";
    all.range = {0, 40};
    const std::vector<EpisodeSample> doubled = PlanSamples(thirty, all, 60.0);
    ASSERT_EQ(doubled.size(), 79u);
    for (size_t i = 0; i < doubled.size(); ++i) EXPECT_EQ(doubled[i].frame, static_cast<int64_t>(i / 2)) << i;
  }
  // Image names in Unix milliseconds: frames 33 and 34 ms apart, at 1.7e9 s.
  // Twice their rate still writes each frame twice, their rate once.
  {
    Session named = testing::MakeSession(60, 30.0);
    for (auto& f : named.frames) f.t_s = 1700000000.0 + std::round(f.index * 1000.0 / 30.0) / 1000.0;
    Episode all;
    all.id = "all";
    all.range = {0, 60};
    const std::vector<EpisodeSample> doubled = PlanSamples(named, all, 60.0);
    ASSERT_EQ(doubled.size(), 119u);
    for (size_t i = 0; i < doubled.size(); ++i) EXPECT_EQ(doubled[i].frame, static_cast<int64_t>(i / 2)) << i;
    const std::vector<EpisodeSample> same = PlanSamples(named, all, 30.0);
    ASSERT_EQ(same.size(), 60u);
    for (size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i].frame, static_cast<int64_t>(i)) << i;
  }
  // Two frames with one timestamp (an image folder's) do not hold the
  // sampling on them: the frames after them are still reached.
  for (auto& f : s.frames) f.t_s = f.index / 60.0;
  s.frames[40].t_s = s.frames[41].t_s;
  e.range = {30, 70};
  const std::vector<EpisodeSample> past_twin = PlanSamples(s, e, 60.0);
  EXPECT_EQ(past_twin.back().frame, 69);
  EXPECT_EQ(past_twin[20].frame, 50);
  e.range = {200, 300};
  EXPECT_THROW(PlanSamples(s, e, 30), Error);
}

TEST(CropResize, CentreCropsToTargetAspect) {
  cv::Mat wide(1080, 1920, CV_8UC3, cv::Scalar(0, 0, 255));
  wide(cv::Rect(240, 0, 1440, 1080)).setTo(cv::Scalar(10, 20, 30));
  cv::Mat out = CropResize(wide, 640, 480);
  ASSERT_EQ(out.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(out, cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30)), cv::NORM_INF), 0);
  cv::Mat tall(800, 480, CV_8UC1, cv::Scalar(0));
  tall(cv::Rect(0, 220, 480, 360)).setTo(200);
  out = CropResize(tall, 640, 480);
  ASSERT_EQ(out.channels(), 3);
  EXPECT_EQ(cv::norm(out, cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 200, 200)), cv::NORM_INF), 0);
}

// The intrinsics of a centre crop and resize describe the pixels it makes: a
// point projected by the source camera and carried through the crop and the
// scaling lands where the new camera projects it.
TEST(CropResize, CameraOfTheOutputProjectsWhereTheCropPutsThePixels) {
  const geometry::CameraIntrinsics source = geometry::CameraFromHorizontalFov(1280, 720, 67.0);
  const geometry::CameraIntrinsics out = CameraAfterCropResize(source, 640, 480);
  EXPECT_EQ(out.width, 640);
  EXPECT_EQ(out.height, 480);
  EXPECT_NEAR(out.cx, 319.5, 1e-9);  // (639.5 - 160 + 0.5) * 2/3 - 0.5
  EXPECT_NEAR(out.cy, 239.5, 1e-9);
  EXPECT_NEAR(out.fx, source.fx * 480.0 / 720.0, 1e-9);
  const cv::Rect window = CropResizeWindow({1280, 720}, 640, 480);
  EXPECT_EQ(window, cv::Rect(160, 0, 960, 720));
  for (const auto& [x, y, z] : {std::array<double, 3>{0.3, -0.2, 2.0}, {-0.4, 0.25, 1.5}}) {
    const double u = source.fx * x / z + source.cx, v = source.fy * y / z + source.cy;
    const double s = 640.0 / window.width;  // pixel centres: i covers [i, i+1)
    const double u_out = (u - window.x + 0.5) * s - 0.5, v_out = (v - window.y + 0.5) * s - 0.5;
    EXPECT_NEAR(out.fx * x / z + out.cx, u_out, 1e-9);
    EXPECT_NEAR(out.fy * y / z + out.cy, v_out, 1e-9);
  }
}

}  // namespace
}  // namespace egonav::dataset
