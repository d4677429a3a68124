#include "core/util/json_io.h"

#include <set>
#include <string>
#include <vector>

#include "core/util/atomic_file.h"

namespace egonav {
namespace {

// nlohmann's "[json.exception.parse_error.101] parse error at line 2, column 1:
// syntax error ..." as "not valid JSON at line 2, column 1 (byte 45): syntax
// error ...": the library's tag is no help to a user.
std::string ParseErrorText(const nlohmann::json::parse_error& e) {
  const std::string message = e.what(), marker = "parse error at ";
  const std::string byte = "(byte " + std::to_string(e.byte) + ")";
  const size_t at = message.find(marker);
  const size_t colon = at == std::string::npos ? at : message.find(": ", at);
  if (colon == std::string::npos) return "not valid JSON " + byte + ": " + message;
  const size_t place = at + marker.size();
  return "not valid JSON at " + message.substr(place, colon - place) + " " + byte + message.substr(colon);
}

// JSON allows a key twice in one object and nlohmann keeps the last value;
// in a preset or a calibration that is a slip (two edits of one field), and
// which one counts must not be decided in silence. Tracks the keys of every
// open object while parsing and throws at the second one.
class DuplicateKeyCheck {
 public:
  DuplicateKeyCheck(const std::string& what, const std::filesystem::path& path) : what_(what), path_(path) {}
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start: open_.push_back({{}, {}, false}); break;
      case Event::array_start: open_.push_back({{}, {}, true}); break;
      case Event::object_end:
      case Event::array_end:
        if (!open_.empty()) open_.pop_back();
        break;
      case Event::key: {
        Open& object = open_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second)
          throw Error(what_, path_.string(), "names '" + Name() + "' twice (JSON keeps the last; remove one)");
        break;
      }
      case Event::value: break;
    }
    return true;
  }

 private:
  struct Open {
    std::set<std::string> keys;  // an object's keys so far
    std::string key;             // the key whose value is being read
    bool array;
  };
  // Where the parser is, from the open objects and arrays: "motion.kalman_q", "b[].x".
  std::string Name() const {
    std::string name;
    for (const Open& open : open_) {
      if (open.array) {
        name += "[]";
        continue;
      }
      if (!name.empty()) name += '.';
      name += open.key;
    }
    return name;
  }
  const std::string& what_;
  const std::filesystem::path& path_;
  std::vector<Open> open_;
};

}  // namespace

nlohmann::json ReadJsonFile(const std::filesystem::path& path, const std::string& what) {
  return ParseJsonText(ReadFileBytes(path, what), what, path);
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& what, const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(text, DuplicateKeyCheck(what, path));
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(what, path.string(), ParseErrorText(e));
  } catch (const nlohmann::json::exception& e) {
    // The parser's other complaint: a number too large for a double ("1e400").
    std::string message = e.what();
    if (const size_t tag_end = message.find("] "); message.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos)
      message.erase(0, tag_end + 2);
    throw Error(what, path.string(), "not valid JSON: " + message);
  }
}

void WriteJsonFile(const std::filesystem::path& path, const nlohmann::json& doc) {
  WriteFileAtomic(path, doc.dump(1) + "\n");
}

JsonFields::JsonFields(const nlohmann::json& object, std::string what, std::string where,
                       std::string prefix)
    : object_(object), what_(std::move(what)), where_(std::move(where)), prefix_(std::move(prefix)) {
  if (!object_.is_object())
    throw Error(what_, where_,
                (prefix_.empty() ? std::string("top level") : "'" + prefix_ + "'") +
                    " must be a JSON object, found " + object_.type_name());
}

bool JsonFields::Has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json& JsonFields::Object(const std::string& key) {
  used_.insert(key);
  if (!object_.contains(key)) Fail(key, "is missing");
  const nlohmann::json& value = object_.at(key);
  if (!value.is_object()) Fail(key, "must be an object, found " + std::string(value.type_name()));
  return value;
}

const nlohmann::json& JsonFields::Array(const std::string& key) {
  used_.insert(key);
  if (!object_.contains(key)) Fail(key, "is missing");
  const nlohmann::json& value = object_.at(key);
  if (!value.is_array()) Fail(key, "must be an array, found " + std::string(value.type_name()));
  return value;
}

void JsonFields::RejectUnknown() const {
  for (auto it = object_.begin(); it != object_.end(); ++it)
    if (!used_.count(it.key())) Fail(it.key(), "is not a known field");
}

void JsonFields::Fail(const std::string& key, const std::string& problem) const {
  throw Error(what_, where_, "field '" + FieldName(key) + "' " + problem);
}

}  // namespace egonav
