// Reading JSON with errors that name the file and the field.
//
//   nlohmann::json doc = egonav::ReadJsonFile(path, "calibration");
//   egonav::JsonFields f(doc, "calibration", path.string());
//   double fx = f.Required<double>("fx");
//   f.Optional("distortion", camera.distortion);
//   f.RejectUnknown();   // a typo in a preset is an error, not a silent default
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/util/error.h"

namespace egonav {

// Parses a JSON file; a syntax error names the file and the byte offset.
nlohmann::json ReadJsonFile(const std::filesystem::path& path, const std::string& what);
// The same for a file's bytes already read.
nlohmann::json ParseJsonText(const std::string& text, const std::string& what, const std::filesystem::path& path);

// Writes `doc` (pretty-printed) atomically.
void WriteJsonFile(const std::filesystem::path& path, const nlohmann::json& doc);

// Typed access to the fields of one JSON object. `what` and `where` prefix
// every error ("session", "/x/session.json"); `prefix` locates nested objects
// ("frames[12].").
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string what, std::string where,
             std::string prefix = "");

  bool Has(const std::string& key) const;

  // Options and presets: a null value is an error, not the default. Session
  // fields keep null = unknown (JSON has no NaN); an option has no unknown
  // value, and a null there is a typo or a non-finite number written out,
  // which must not load as a different setting in silence.
  void RejectNulls() { nulls_are_errors_ = true; }

  template <typename T>
  T Required(const std::string& key) {
    used_.insert(key);
    if (!object_.contains(key)) Fail(key, "is missing");
    return Convert<T>(key, object_.at(key));
  }

  // Leaves `value` unchanged (the default) when the key is absent, or null
  // unless RejectNulls() was called.
  template <typename T>
  void Optional(const std::string& key, T& value) {
    used_.insert(key);
    if (!object_.contains(key)) return;
    const nlohmann::json& found = object_.at(key);
    if (found.is_null()) {
      // Not "leave it out": a preset without "base" must name every field.
      if (nulls_are_errors_) Fail(key, "is null: give a value (JSON writes a number that is not finite as null)");
      return;
    }
    value = Convert<T>(key, found);
  }

  const nlohmann::json& Object(const std::string& key);  // required, must be an object
  const nlohmann::json& Array(const std::string& key);   // required, must be an array

  // Throws naming the first key that no Required/Optional/Object/Array call read.
  void RejectUnknown() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  std::string FieldName(const std::string& key) const { return prefix_ + key; }
  const std::string& what() const { return what_; }
  const std::string& where() const { return where_; }

 private:
  template <typename T>
  T Convert(const std::string& key, const nlohmann::json& value) const {
    // A count given as 12.7 had been taken as 12 in silence, and 1e10 as
    // whatever the conversion made of it.
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (value.is_number_float()) {
        const double x = value.get<double>();
        const double end = std::ldexp(1.0, std::numeric_limits<T>::digits);  // the first value past T's range
        if (x != std::floor(x)) Fail(key, "must be a whole number, got " + value.dump());
        if (!(x >= (std::is_signed_v<T> ? -end : 0.0) && x < end)) Fail(key, "is out of range, got " + value.dump());
        return static_cast<T>(x);
      }
      const bool out_of_range = value.is_number_unsigned() ? !std::in_range<T>(value.template get<uint64_t>())
                                                           : value.is_number_integer() &&
                                                                 !std::in_range<T>(value.template get<int64_t>());
      if (out_of_range) Fail(key, "is out of range, got " + value.dump());
    }
    try {
      return value.get<T>();
    } catch (const nlohmann::json::exception&) {
      // A list is the right type with a wrong element: that element is named
      // ([0.1, 0, 0, 0, null] had been "has the wrong type (array)").
      if constexpr (IsVector<T>::value)
        if (value.is_array())
          for (size_t i = 0; i < value.size(); ++i) try {
              (void)value[i].template get<typename T::value_type>();
            } catch (const nlohmann::json::exception&) {
              Fail(key, "element " + std::to_string(i) + " has the wrong type (" + value[i].type_name() + ")");
            }
      Fail(key, "has the wrong type (" + std::string(value.type_name()) + ")");
    }
  }

  template <typename U>
  struct IsVector : std::false_type {};
  template <typename U, typename A>
  struct IsVector<std::vector<U, A>> : std::true_type {};

  const nlohmann::json& object_;
  std::string what_, where_, prefix_;
  std::set<std::string> used_;
  bool nulls_are_errors_ = false;
};

// Options structs whose fields are plain JSON values list them once, in a
// generic lambda that works for const and non-const structs, and get both
// directions from it (the reader rejects unknown fields and calls Check()):
//
//   constexpr auto kVoFields = [](auto& o, auto&& field) {
//     field("min_parallax_px", o.min_parallax_px);
//     field("ransac_method", o.ransac_method);
//   };
//   json j = FieldsToJson(options, kVoFields);
//   VoOptions o = FieldsFromJson<VoOptions>(j, "vo options", path, kVoFields);
// Throws Error(what, "", "field 'x' must be a finite number") for the first
// floating-point field that is NaN or infinite: JSON writes those as null, so
// options holding one would be saved into a session that cannot be read back.
template <typename Options, typename FieldList>
void RequireFiniteFields(const Options& options, const std::string& what, FieldList list) {
  list(options, [&](const char* name, const auto& value) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(value)>>)
      if (!std::isfinite(value)) throw Error(what, "", std::string("field '") + name + "' must be a finite number");
  });
}

template <typename Options, typename FieldList>
nlohmann::json FieldsToJson(const Options& options, FieldList list) {
  nlohmann::json j = nlohmann::json::object();
  list(options, [&](const char* name, const auto& value) { j[name] = value; });
  return j;
}

template <typename Options, typename FieldList>
Options FieldsFromJson(const nlohmann::json& j, const std::string& what, const std::string& where,
                       FieldList list) {
  JsonFields f(j, what, where);
  f.RejectNulls();
  Options options;
  list(options, [&](const char* name, auto& value) { f.Optional(name, value); });
  f.RejectUnknown();
  options.Check();
  return options;
}

}  // namespace egonav
