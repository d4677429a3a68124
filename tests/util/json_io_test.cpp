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
            "vo options: s.json: field 'gaze_deg' is null (give a value, or leave the field out for the "
            "default)");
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
