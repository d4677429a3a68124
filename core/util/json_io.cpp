#include "core/util/json_io.h"

#include "core/util/atomic_file.h"

namespace egonav {

nlohmann::json ReadJsonFile(const std::filesystem::path& path, const std::string& what) {
  std::string text = ReadFileBytes(path, what);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(what, path.string(),
                "not valid JSON (byte " + std::to_string(e.byte) + "): " + e.what());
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
