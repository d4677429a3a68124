// .npy round trips, the golden files written by NumPy, and bad files.
#include <gtest/gtest.h>

#include <cmath>

#include "core/util/atomic_file.h"
#include "core/util/npy.h"
#include "tests/test_support.h"

namespace egonav {
namespace {

TEST(Npy, RoundTripsTypesAndShapes) {
  testing::TempDir dir;
  const std::vector<float> f = {1.5f, -2.f, 3.25f, 0.f, 1e-30f, 7.f};
  WriteNpy(dir / "f.npy", MakeNpy(f, {2, 3}));
  NpyArray a = ReadNpy(dir / "f.npy");
  EXPECT_EQ(a.dtype, "<f4");
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(a.Values<float>(), f);
  EXPECT_THROW(a.Values<double>(), Error);

  const std::vector<int64_t> i = {-1, 5, 1LL << 40};
  WriteNpy(dir / "i.npy", MakeNpy(i, {3}));
  EXPECT_EQ(ReadNpy(dir / "i.npy").Values<int64_t>(), i);
  EXPECT_EQ(ReadNpy(dir / "i.npy").shape, (std::vector<int64_t>{3}));

  WriteNpy(dir / "u.npy", MakeNpy(std::vector<uint8_t>{7}, {}));
  NpyArray u = ReadNpy(dir / "u.npy");
  EXPECT_TRUE(u.shape.empty());
  EXPECT_EQ(u.Values<uint8_t>(), std::vector<uint8_t>{7});

  WriteNpy(dir / "e.npy", MakeNpy(std::vector<double>{}, {0, 4}));
  EXPECT_EQ(ReadNpy(dir / "e.npy").shape, (std::vector<int64_t>{0, 4}));
  // Format 1.0 with the header padded so the data starts at a multiple of 64.
  const std::string bytes = ReadFileBytes(dir / "f.npy", "npy");
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ((bytes.size() - f.size() * 4) % 64, 0u);
  EXPECT_THROW(MakeNpy(f, {4}), Error);
}

TEST(Npy, ReadsFilesWrittenByNumPy) {
  EGONAV_REQUIRE_SHARED_DATA(dir, "golden_superpoint");
  NpyArray u8 = ReadNpy(dir / "kitti06-12_native" / "input_u8.npy");
  EXPECT_EQ(u8.dtype, "|u1");
  EXPECT_EQ(u8.shape, (std::vector<int64_t>{370, 1226}));
  NpyArray kp = ReadNpy(dir / "tum_1341847981.726650" / "max1024_keypoints.npy");
  EXPECT_EQ(kp.shape, (std::vector<int64_t>{1024, 2}));
  for (float v : kp.Values<float>()) EXPECT_EQ(v, std::round(v));  // integer pixel positions
  NpyArray m = ReadNpy(dir / ".." / "golden_lightglue" / "tum_1341847981.726650__tum_1341847982.730674" /
                       "matches0_th0.1.npy");
  EXPECT_EQ(m.dtype, "<i8");
  EXPECT_EQ(m.Values<int64_t>(), std::vector<int64_t>(512, -1));
}

TEST(Npy, BadFilesNameThePath) {
  testing::TempDir dir;
  WriteFileAtomic(dir / "text.npy", "hello, not numpy");
  WriteNpy(dir / "good.npy", MakeNpy(std::vector<float>(100, 1.f), {10, 10}));
  std::string good = ReadFileBytes(dir / "good.npy", "npy");
  WriteFileAtomic(dir / "short.npy", good.substr(0, good.size() - 4));
  std::string big_endian = good;
  big_endian.replace(big_endian.find("<f4"), 3, ">f4");
  WriteFileAtomic(dir / "big.npy", big_endian);
  std::string fortran = good;
  fortran.replace(fortran.find("False"), 5, "True ");
  WriteFileAtomic(dir / "fortran.npy", fortran);
  for (const char* name : {"text.npy", "short.npy", "big.npy", "fortran.npy", "missing.npy"}) {
    try {
      ReadNpy(dir / name);
      ADD_FAILURE() << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace egonav
