#include "core/util/json_io.h"

#include <limits>

#include "core/util/atomic_file.h"
#include "tests/test_support.h"

namespace egonav {
namespace {
using testing::ErrorOf;
using testing::TempDir;

TEST(JsonIo, SyntaxErrorNamesFileAndOffset) {
  TempDir dir;
  WriteFileAtomic(dir / "bad.json", "{\"a\": 1,,}");
  std::string message = ErrorOf([&] { ReadJsonFile(dir / "bad.json", "preset"); });
  EXPECT_NE(message.find("preset: "), std::string::npos) << message;
  EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
  EXPECT_NE(message.find("not valid JSON at line 1, column 9 (byte 9): syntax error"), std::string::npos)
      << message;
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << "the library's tag is no help: " << message;
}

// A number too large for a double is the parser's other complaint: it had
// ended the program as an internal error (exit 70).
TEST(JsonIo, NumberOverflowIsAnErrorNamingTheFile) {
  TempDir dir;
  WriteFileAtomic(dir / "big.json", "{\"fx\": 1e400}");
  const std::string message = ErrorOf([&] { ReadJsonFile(dir / "big.json", "calibration"); });
  EXPECT_NE(message.find("calibration: " + (dir / "big.json").string() + ": not valid JSON: number overflow"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
}

// Counts are whole numbers in range: 12.7 had been taken as 12 in silence.
TEST(JsonFields, IntegerFieldsRefuseFractionsAndOutOfRange) {
  const nlohmann::json j = {{"a", 12.7}, {"b", 1e10}, {"c", 10000000000LL}, {"d", 12.0}, {"e", -3}};
  JsonFields f(j, "preset", "p.json");
  int value = 0;
  EXPECT_NE(ErrorOf([&] { f.Optional("a", value); }).find("'a' must be a whole number, got 12.7"), std::string::npos)
      << ErrorOf([&] { f.Optional("a", value); });
  EXPECT_NE(ErrorOf([&] { f.Optional("b", value); }).find("is out of range"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { f.Optional("c", value); }).find("is out of range"), std::string::npos);
  f.Optional("d", value);
  EXPECT_EQ(value, 12);
  int64_t wide = 0;
  f.Optional("c", wide);
  EXPECT_EQ(wide, 10000000000LL);
  unsigned count = 0;
  EXPECT_NE(ErrorOf([&] { f.Optional("e", count); }).find("is out of range"), std::string::npos);
}

TEST(JsonFields, TypedAccessAndDefaults) {
  nlohmann::json j = {{"fx", 500.5}, {"name", "cam"}, {"n", 3}};
  JsonFields f(j, "calibration", "c.json");
  EXPECT_DOUBLE_EQ(f.Required<double>("fx"), 500.5);
  int n = 0;
  f.Optional("n", n);
  EXPECT_EQ(n, 3);
  std::string name = "default";
  f.Optional("name", name);
  EXPECT_EQ(name, "cam");
  double absent = 7;
  f.Optional("absent", absent);
  EXPECT_EQ(absent, 7);
  f.RejectUnknown();
}

TEST(JsonFields, ErrorsNameTheField) {
  nlohmann::json j = {{"fx", "five hundred"}, {"typo_field", 1}};
  JsonFields f(j, "calibration", "c.json", "camera.");
  EXPECT_EQ(ErrorOf([&] { f.Required<double>("fx"); }),
            "calibration: c.json: field 'camera.fx' has the wrong type (string)");
  EXPECT_EQ(ErrorOf([&] { f.Required<double>("fy"); }),
            "calibration: c.json: field 'camera.fy' is missing");
  EXPECT_EQ(ErrorOf([&] { f.RejectUnknown(); }),
            "calibration: c.json: field 'camera.typo_field' is not a known field");
}

TEST(JsonFields, NullIsTheDefaultUnlessNullsAreRejected) {
  nlohmann::json j = {{"gaze_deg", nullptr}};
  JsonFields session_fields(j, "session", "s.json");
  double unknown = 7;
  session_fields.Optional("gaze_deg", unknown);
  EXPECT_EQ(unknown, 7) << "a session's null means unknown";

  JsonFields option_fields(j, "vo options", "s.json");
  option_fields.RejectNulls();
  EXPECT_EQ(ErrorOf([&] { option_fields.Optional("gaze_deg", unknown); }),
            "vo options: s.json: field 'gaze_deg' is null: give a value (JSON writes a number that is not finite "
            "as null)");
}

// A key twice in one object is refused, naming it: JSON keeps the last value,
// and which of two edits of a preset's field counted had been decided in silence.
TEST(JsonIo, AKeyTwiceInOneObjectIsAnError) {
  TempDir dir;
  WriteFileAtomic(dir / "p.json", R"({"base": "default", "kalman_q": 0.01, "kalman_q": 0.02})");
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(dir / "p.json", "motion preset"); }),
            "motion preset: " + (dir / "p.json").string() + ": names 'kalman_q' twice (JSON keeps the last; remove one)");
  WriteFileAtomic(dir / "n.json", R"({"a": {"x": 1}, "b": [{"x": 1, "y": {"x": 2}}, {"x": 3, "x": 4}]})");
  EXPECT_NE(ErrorOf([&] { ReadJsonFile(dir / "n.json", "session"); }).find("names 'b[].x' twice"), std::string::npos);
  // The same key in different objects is fine.
  WriteFileAtomic(dir / "ok.json", R"({"x": 0, "a": {"x": 1}, "b": [{"x": 1}, {"x": 2}]})");
  EXPECT_EQ(ReadJsonFile(dir / "ok.json", "session")["b"][1]["x"], 2);
}

struct TwoFields {
  int count = 1;
  double rate_hz = 30;
};
constexpr auto kTwoFields = [](auto& o, auto&& field) {
  field("count", o.count);
  field("rate_hz", o.rate_hz);
};

TEST(JsonFields, NonFiniteOptionsAreRefusedBeforeTheyAreWrittenAsNull) {
  TwoFields o;
  EXPECT_NO_THROW(RequireFiniteFields(o, "rate options", kTwoFields));
  o.rate_hz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FieldsToJson(o, kTwoFields).dump(), R"({"count":1,"rate_hz":null})") << "why: JSON has no infinity";
  EXPECT_EQ(ErrorOf([&] { RequireFiniteFields(o, "rate options", kTwoFields); }),
            "rate options: field 'rate_hz' must be a finite number");
}

TEST(JsonFields, RejectsNonObjects) {
  nlohmann::json j = nlohmann::json::array({1, 2});
  EXPECT_EQ(ErrorOf([&] { JsonFields f(j, "session", "s.json"); }),
            "session: s.json: top level must be a JSON object, found array");
}

}  // namespace
}  // namespace egonav
