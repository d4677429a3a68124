// Session (de)serialisation. The per-frame table is the bulk of a session
// (36000 rows for 10 minutes at 60 fps), so it is written column-named and
// row-wise, one compact row per line, and read with direct type checks.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/dataset/session.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"

namespace egonav::dataset {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;
constexpr const char* kWhat = "session";

// ---- per-frame table ------------------------------------------------------

// How a cell of the table is read: the reader checks the JSON type before
// converting, so a bad cell reports its row and column instead of a generic
// nlohmann exception.
enum class Cell { kInt, kDouble, kBool, kString };

// Rotations are two quaternion columns groups; their components are gathered
// per row here (written from, read into) and converted once per row.
struct RowScratch {
  Eigen::Quaterniond motion_q, world_q;
};

struct Column {
  const char* name;
  Cell cell;
  std::function<void(const FrameRecord&, const RowScratch&, json&)> write;  // appends to a row
  std::function<void(FrameRecord&, RowScratch&, const json&)> read;         // value type-checked
  // Columns added to schema 1 after its first files were written: files
  // without them load, and the field keeps its default.
  bool optional = false;
};

const std::vector<Column>& Columns() {
  using F = FrameRecord;
  using S = RowScratch;
  static const std::vector<Column> columns = [] {
    std::vector<Column> c;
    auto add = [&](const char* name, Cell cell, auto write, auto read) {
      c.push_back({name, cell, write, read});
    };
#define EGONAV_INT(name, member)                                                              \
  add(name, Cell::kInt, [](const F& f, const S&, json& row) { row.push_back(static_cast<int64_t>(f.member)); }, \
      [](F& f, S&, const json& v) { f.member = static_cast<decltype(f.member)>(v.get<int64_t>()); })
#define EGONAV_DOUBLE(name, member)                                                 \
  add(name, Cell::kDouble, [](const F& f, const S&, json& row) { row.push_back(f.member); }, \
      [](F& f, S&, const json& v) { f.member = v.get<double>(); })
#define EGONAV_BOOL(name, member)                                                 \
  add(name, Cell::kBool, [](const F& f, const S&, json& row) { row.push_back(f.member); }, \
      [](F& f, S&, const json& v) { f.member = v.get<bool>(); })
#define EGONAV_QUAT(name, quat, component)                                                     \
  add(name, Cell::kDouble, [](const F&, const S& s, json& row) { row.push_back(s.quat.component()); }, \
      [](F&, S& s, const json& v) { s.quat.component() = v.get<double>(); })
    EGONAV_INT("index", index);
    EGONAV_DOUBLE("t_s", t_s);
    // VO diagnostics
    EGONAV_INT("vo_keypoints", vo.keypoints);
    EGONAV_INT("vo_matches", vo.matches);
    EGONAV_INT("vo_inliers", vo.inliers);
    EGONAV_DOUBLE("vo_inlier_ratio", vo.inlier_ratio);
    EGONAV_DOUBLE("vo_parallax_px", vo.parallax_px);
    EGONAV_INT("vo_keyframe", vo.keyframe);
    add("vo_status", Cell::kString,
        [](const F& f, const S&, json& row) { row.push_back(vo::ToString(f.vo.status)); },
        [](F& f, S&, const json& v) { f.vo.status = vo::FrameStatusFromString(v.get_ref<const std::string&>()); });
    EGONAV_BOOL("vo_measured", vo.measured);
    c.back().optional = true;
    // relative motion prev_from_curr
    EGONAV_DOUBLE("motion_t_s", motion.t_s);
    EGONAV_DOUBLE("motion_dt_s", motion.dt_s);
    EGONAV_QUAT("motion_qx", motion_q, x);
    EGONAV_QUAT("motion_qy", motion_q, y);
    EGONAV_QUAT("motion_qz", motion_q, z);
    EGONAV_QUAT("motion_qw", motion_q, w);
    EGONAV_DOUBLE("motion_dir_x", motion.direction_in_prev.x());
    EGONAV_DOUBLE("motion_dir_y", motion.direction_in_prev.y());
    EGONAV_DOUBLE("motion_dir_z", motion.direction_in_prev.z());
    EGONAV_BOOL("motion_rotation_valid", motion.rotation_valid);
    EGONAV_BOOL("motion_translation_valid", motion.translation_valid);
    EGONAV_BOOL("motion_stationary", motion.stationary);
    EGONAV_DOUBLE("motion_parallax_rate_px_s", motion.parallax_rate_px_s);
    c.back().optional = true;
    // pose in the VO world
    EGONAV_DOUBLE("world_tx", world_from_cam.translation().x());
    EGONAV_DOUBLE("world_ty", world_from_cam.translation().y());
    EGONAV_DOUBLE("world_tz", world_from_cam.translation().z());
    EGONAV_QUAT("world_qx", world_q, x);
    EGONAV_QUAT("world_qy", world_q, y);
    EGONAV_QUAT("world_qz", world_q, z);
    EGONAV_QUAT("world_qw", world_q, w);
    // automatic label layer
    EGONAV_DOUBLE("v_raw", signals.v_raw);
    EGONAV_DOUBLE("w_raw", signals.w_raw);
    EGONAV_DOUBLE("v_clipped", signals.v_clipped);
    EGONAV_DOUBLE("w_clipped", signals.w_clipped);
    EGONAV_DOUBLE("v_median", signals.v_median);
    EGONAV_DOUBLE("w_median", signals.w_median);
    EGONAV_DOUBLE("v_filtered", signals.v_filtered);
    EGONAV_DOUBLE("w_filtered", signals.w_filtered);
    EGONAV_BOOL("signal_valid", signals.valid);
    EGONAV_BOOL("signal_v_valid", signals.v_valid);
    EGONAV_BOOL("signal_w_valid", signals.w_valid);
    add("discrete", Cell::kString,
        [](const F& f, const S&, json& row) { row.push_back(motion::ToString(f.signals.discrete)); },
        [](F& f, S&, const json& v) { f.signals.discrete = motion::ActionFromString(v.get_ref<const std::string&>()); });
    add("action", Cell::kString,
        [](const F& f, const S&, json& row) { row.push_back(motion::ToString(f.signals.action)); },
        [](F& f, S&, const json& v) { f.signals.action = motion::ActionFromString(v.get_ref<const std::string&>()); });
#undef EGONAV_INT
#undef EGONAV_DOUBLE
#undef EGONAV_BOOL
#undef EGONAV_QUAT
    return c;
  }();
  return columns;
}

// Quaternions are written normalised; reading normalises again, so a file
// edited by hand with rounded values still gives a rotation.
Eigen::Matrix3d RotationOf(const Eigen::Quaterniond& q, const std::string& field, const std::string& where) {
  if (!(q.norm() > 1e-6)) throw Error(kWhat, where, "field '" + field + "' is a zero quaternion");
  return q.normalized().toRotationMatrix();
}

// The quaternion a rotation is saved as: rounded to 12 decimals (1e-12 rad,
// far below any pose's accuracy), and where such a quaternion reads back as
// the very same matrix (the session was loaded from a file), that one. An
// unedited session so saves the same numbers again: matrix -> quaternion ->
// matrix had moved their last digits on every save, and never settled.
Eigen::Quaterniond QuaternionForFile(const Eigen::Matrix3d& rotation) {
  constexpr double kSteps = 1e12;  // per unit: the values are k / 1e12, the doubles nearest those
  const Eigen::Quaterniond exact = Eigen::Quaterniond(rotation).normalized();
  const Eigen::Vector4d steps = (exact.coeffs() * kSteps).array().round();
  auto quaternion = [&](const Eigen::Vector4d& k) {
    return Eigen::Quaterniond(k[3] / kSteps, k[0] / kSteps, k[1] / kSteps, k[2] / kSteps);
  };
  // The rounded quaternion first, then those a step off in some components
  // (reading normalises, which can move a rounded value across half a step).
  constexpr double kOffset[3] = {0, -1, 1};
  for (int offsets = 0; offsets < 81; ++offsets) {
    Eigen::Vector4d k = steps;
    for (int i = 0, code = offsets; i < 4; ++i, code /= 3) k[i] += kOffset[code % 3];
    const Eigen::Quaterniond q = quaternion(k);
    if (q.normalized().toRotationMatrix() == rotation) return q;
  }
  return quaternion(steps);
}

bool CellTypeOk(Cell cell, const json& v) {
  switch (cell) {
    case Cell::kInt: return v.is_number_integer();
    case Cell::kDouble: return v.is_number();
    case Cell::kBool: return v.is_boolean();
    case Cell::kString: return v.is_string();
  }
  return false;
}

json FramesToJson(const std::vector<FrameRecord>& frames) {
  const auto& columns = Columns();
  json names = json::array();
  for (const Column& c : columns) names.push_back(c.name);
  json rows = json::array();
  rows.get_ref<json::array_t&>().reserve(frames.size());
  for (const FrameRecord& f : frames) {
    RowScratch scratch{QuaternionForFile(f.motion.prev_R_curr), QuaternionForFile(f.world_from_cam.linear())};
    json row = json::array();
    row.get_ref<json::array_t&>().reserve(columns.size());
    for (const Column& c : columns) c.write(f, scratch, row);
    rows.push_back(std::move(row));
  }
  return {{"columns", std::move(names)}, {"rows", std::move(rows)}};
}

std::vector<FrameRecord> FramesFromJson(const json& j, const std::string& where) {
  JsonFields f(j, kWhat, where, "frames.");
  const json& names = f.Array("columns");
  const json& rows = f.Array("rows");
  f.RejectUnknown();
  const auto& columns = Columns();
  std::unordered_map<std::string, size_t> known;
  for (size_t i = 0; i < columns.size(); ++i) known[columns[i].name] = i;
  // file column position -> known column
  std::vector<const Column*> order;
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!names[i].is_string())
      throw Error(kWhat, where, "field 'frames.columns[" + std::to_string(i) + "]' must be a string");
    const std::string& name = names[i].get_ref<const std::string&>();
    auto it = known.find(name);
    if (it == known.end())
      throw Error(kWhat, where, "field 'frames.columns' names an unknown column '" + name + "'");
    if (!seen.insert(name).second)
      throw Error(kWhat, where, "field 'frames.columns' names column '" + name + "' twice");
    order.push_back(&columns[it->second]);
  }
  for (const Column& c : columns)
    if (!seen.count(c.name) && !c.optional)
      throw Error(kWhat, where, "field 'frames.columns' lacks the column '" + std::string(c.name) + "'");

  std::vector<FrameRecord> frames(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const json& row = rows[k];
    std::string row_name = "frames[" + std::to_string(k) + "]";
    if (!row.is_array())
      throw Error(kWhat, where, "field '" + row_name + "' must be an array, found " + row.type_name());
    if (row.size() != order.size())
      throw Error(kWhat, where,
                  "field '" + row_name + "' has " + std::to_string(row.size()) + " values, expected " +
                      std::to_string(order.size()) + " (one per column)");
    FrameRecord& fr = frames[k];
    RowScratch scratch;
    for (size_t i = 0; i < order.size(); ++i) {
      const Column& c = *order[i];
      const json& v = row[i];
      if (!CellTypeOk(c.cell, v))
        throw Error(kWhat, where,
                    "field '" + row_name + "." + c.name + "' has the wrong type (" + v.type_name() + ")");
      try {
        c.read(fr, scratch, v);
      } catch (const Error& e) {
        throw Error(kWhat, where, "field '" + row_name + "." + c.name + "': " + e.problem());
      }
    }
    fr.motion.prev_R_curr = RotationOf(scratch.motion_q, row_name + ".motion_q", where);
    fr.world_from_cam.linear() = RotationOf(scratch.world_q, row_name + ".world_q", where);
    if (k > 0 && fr.index <= frames[k - 1].index)
      throw Error(kWhat, where, "field '" + row_name + ".index' must be larger than the previous frame's (" +
                                    std::to_string(frames[k - 1].index) + ")");
    if (fr.index < 0) throw Error(kWhat, where, "field '" + row_name + ".index' must be >= 0");
    // Exports sample frames by their time: a time going back (or not a
    // number) would repeat one frame over most of an episode.
    if (!std::isfinite(fr.t_s)) throw Error(kWhat, where, "field '" + row_name + ".t_s' must be a finite number");
    if (k > 0 && fr.t_s < frames[k - 1].t_s) {
      char previous[48];
      std::snprintf(previous, sizeof previous, "%.6f s", frames[k - 1].t_s);
      throw Error(kWhat, where, "field '" + row_name + ".t_s' must not be smaller than the previous frame's (" +
                                    previous + ")");
    }
  }
  return frames;
}

// ---- nested objects ---------------------------------------------------------

json RangeToJson(const FrameRange& r) { return json::array({r.begin, r.end}); }

FrameRange RangeFromJson(const json& j, const std::string& field, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    throw Error(kWhat, where, "field '" + field + "' must be [begin, end] (two integer frame indices)");
  FrameRange r{j[0].get<int64_t>(), j[1].get<int64_t>()};
  if (r.begin < 0 || r.end <= r.begin)
    throw Error(kWhat, where,
                "field '" + field + "' must be a non-empty range [begin, end) with 0 <= begin < end, got [" +
                    std::to_string(r.begin) + ", " + std::to_string(r.end) + "]");
  return r;
}

motion::Action ActionFromJson(const json& j, const std::string& field, const std::string& where) {
  if (!j.is_string()) throw Error(kWhat, where, "field '" + field + "' must be an action name");
  try {
    return motion::ActionFromString(j.get<std::string>());
  } catch (const Error& e) {
    throw Error(kWhat, where, "field '" + field + "': " + e.problem());
  }
}

// Runs a nested parser (options of another module) and prefixes its errors
// with the session file and the field.
template <typename Fn>
auto Nested(const std::string& field, const std::string& where, Fn&& fn) {
  try {
    return fn();
  } catch (const Cancelled&) {
    throw;
  } catch (const Error& e) {
    throw Error(kWhat, where, "in '" + field + "': " + e.problem());
  }
}

json EpisodeToJson(const Episode& e) {
  json prompts = json::array();
  for (const PromptSpan& p : e.prompts) prompts.push_back({{"range", RangeToJson(p.range)}, {"text", p.text}});
  return {{"id", e.id},
          {"range", RangeToJson(e.range)},
          {"instruction", e.instruction},
          {"prompts", std::move(prompts)},
          {"tags", e.tags}};
}

Episode EpisodeFromJson(const json& j, const std::string& prefix, const std::string& where) {
  JsonFields f(j, kWhat, where, prefix);
  Episode e;
  e.id = f.Required<std::string>("id");
  if (e.id.empty()) f.Fail("id", "must not be empty");
  e.range = RangeFromJson(f.Array("range"), prefix + "range", where);
  f.Optional("instruction", e.instruction);
  if (f.Has("prompts")) {
    const json& prompts = f.Array("prompts");
    for (size_t i = 0; i < prompts.size(); ++i) {
      std::string p_prefix = prefix + "prompts[" + std::to_string(i) + "].";
      JsonFields pf(prompts[i], kWhat, where, p_prefix);
      PromptSpan span;
      span.range = RangeFromJson(pf.Array("range"), p_prefix + "range", where);
      span.text = pf.Required<std::string>("text");
      pf.RejectUnknown();
      if (span.range.begin < e.range.begin || span.range.end > e.range.end)
        pf.Fail("range", "lies outside the episode's range");
      e.prompts.push_back(std::move(span));
    }
  }
  if (f.Has("tags")) {
    const json& tags = f.Object("tags");
    for (auto it = tags.begin(); it != tags.end(); ++it) {
      if (!it.value().is_string()) f.Fail("tags." + it.key(), "must be a string");
      e.tags[it.key()] = it.value().get<std::string>();
    }
  }
  f.RejectUnknown();
  return e;
}

json ContentSignatureToJson(const video::ContentSignature& c) {
  json samples = json::array();
  for (const video::ContentSample& sample : c.samples)
    samples.push_back({{"frame", sample.frame}, {"grey", video::GreyToHex(sample.grey)}});
  return {{"width", c.width}, {"height", c.height}, {"samples", std::move(samples)}};
}

// `frame_count`: the session's; every sampled frame is one of them.
video::ContentSignature ContentSignatureFromJson(const json& j, int64_t frame_count, const std::string& where) {
  const std::string prefix = "source.content_signature.";
  JsonFields f(j, kWhat, where, prefix);
  video::ContentSignature c;
  c.width = f.Required<int>("width");
  c.height = f.Required<int>("height");
  if (c.width < 1 || c.height < 1 || c.width > 256 || c.height > 256)
    f.Fail("width", "and height must be in [1, 256] pixels");
  const json& samples = f.Array("samples");
  if (samples.empty()) f.Fail("samples", "is empty (leave content_signature out instead)");
  for (size_t i = 0; i < samples.size(); ++i) {
    JsonFields sf(samples[i], kWhat, where, prefix + "samples[" + std::to_string(i) + "].");
    video::ContentSample sample;
    sample.frame = sf.Required<int64_t>("frame");
    const std::string hex = sf.Required<std::string>("grey");
    try {
      sample.grey = video::GreyFromHex(hex);
    } catch (const std::invalid_argument& e) {
      sf.Fail("grey", std::string("is not hex pixels (") + e.what() + ")");
    }
    sf.RejectUnknown();
    if (sample.grey.size() != static_cast<size_t>(c.width) * c.height)
      sf.Fail("grey", "holds " + std::to_string(sample.grey.size()) + " pixels, not width x height = " +
                          std::to_string(c.width * c.height));
    if (!c.samples.empty() && sample.frame <= c.samples.back().frame) sf.Fail("frame", "must be after the one before");
    if (sample.frame < 0 || sample.frame >= frame_count)
      sf.Fail("frame", "must be one of the session's frames [0, " + std::to_string(frame_count) + ")");
    c.samples.push_back(std::move(sample));
  }
  f.RejectUnknown();
  return c;
}

}  // namespace

nlohmann::json EpisodesToJson(const std::vector<Episode>& episodes) {
  json out = json::array();
  for (const Episode& e : episodes) out.push_back(EpisodeToJson(e));
  return out;
}

std::string NewSessionId() {
  std::random_device device;
  const uint64_t value = (static_cast<uint64_t>(device()) << 32) ^ device() ^
                         static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

namespace {
// The session's text before its top-level "frames" key, read in chunks and
// no further (nullopt when the file has no such key): egonav writes the
// frame table last (SessionDocumentText), and it is most of the file.
std::optional<std::string> TextBeforeFrames(const std::filesystem::path& session_file) {
  std::ifstream in(session_file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  std::vector<char> chunk(1 << 16);
  int depth = 0;
  bool in_string = false, escaped = false;
  size_t string_begin = 0, string_end = 0;  // the last string token, quotes included
  for (size_t at = 0; in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0;) {
    text.append(chunk.data(), static_cast<size_t>(in.gcount()));
    for (; at < text.size(); ++at) {
      const char c = text[at];
      if (in_string) {
        if (escaped) escaped = false;
        else if (c == '\\') escaped = true;
        else if (c == '"') in_string = false, string_end = at + 1;
      } else if (c == '"') {
        in_string = true;
        string_begin = at;
      } else if (c == '{' || c == '[') {
        ++depth;
      } else if (c == '}' || c == ']') {
        --depth;
      } else if (c == ':' && depth == 1 && text.compare(string_begin, string_end - string_begin, "\"frames\"") == 0) {
        text.resize(string_begin);
        return text;
      }
    }
  }
  return std::nullopt;
}

// The head from the text before the frame table, when that holds the whole
// head as egonav writes it (its last key before the frames is there; a file
// in another order is read in full instead).
std::optional<json> HeadBeforeFrames(const std::filesystem::path& session_file) {
  std::optional<std::string> text = TextBeforeFrames(session_file);
  if (!text) return std::nullopt;
  while (!text->empty() && (std::isspace(static_cast<unsigned char>(text->back())) || text->back() == ',')) text->pop_back();
  *text += "}";
  json head = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!head.is_object() || !head.contains("gaze_off_path_median_deg")) return std::nullopt;
  return head;
}
}  // namespace

std::optional<json> ReadSessionHead(const std::filesystem::path& session_file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(session_file, ec)) return std::nullopt;
  try {
    // A batch lists every finished output's source: a 10-minute session is 13 MB, its head a few KB.
    if (std::optional<json> head = HeadBeforeFrames(session_file)) return head;
    // The frame table is most of the file and holds nothing the head has: skipped while parsing.
    json head = json::parse(ReadFileBytes(session_file, "session"), [](int depth, json::parse_event_t event, json& parsed) {
      return !(depth == 1 && event == json::parse_event_t::key && parsed == "frames");
    });
    if (head.is_object()) return head;
  } catch (const std::exception&) {
    // Not a session egonav can read.
  }
  return std::nullopt;
}

void AdoptIdOfReplacedSession(Session& session, const std::filesystem::path& session_file) {
  if (const std::optional<json> head = ReadSessionHead(session_file)) AdoptIdOfReplacedSession(session, *head);
}

void AdoptIdOfReplacedSession(Session& session, const json& head) {
  if (!head.contains("session_id") || !head["session_id"].is_string() || !head.contains("source") ||
      !head["source"].is_object())
    return;
  // Only a session of the same video is replaced by this one; another video
  // processed into the folder is another session.
  const json& source = head["source"];
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string old_path = source.value("path", std::string());
  const bool same_file = fs::weakly_canonical(old_path, ec) == fs::weakly_canonical(session.source.path, ec) && !ec;
  const bool same_name = fs::path(old_path).filename() == fs::path(session.source.path).filename() &&
                         source.value("frame_count", int64_t{-1}) == session.source.frame_count;
  const std::string id = head["session_id"].get<std::string>();
  if (!id.empty() && (same_file || same_name)) session.id = id;
}

nlohmann::json SessionToJson(const Session& s) {
  json corrections = json::array();
  for (const LabelCorrection& c : s.corrections)
    corrections.push_back({{"range", RangeToJson(c.range)}, {"action", motion::ToString(c.action)}});
  json doc = {
      {"schema_version", s.schema_version},
      {"egonav_version", s.egonav_version},
      {"source",
       {{"path", s.source.path},
        {"width", s.source.width},
        {"height", s.source.height},
        {"fps", s.source.fps},
        {"frame_count", s.source.frame_count},
        {"rotation_deg", s.source.rotation_deg},
        {"fingerprint", s.source.fingerprint}}},
      {"camera", geometry::CameraToJson(s.camera)},
      {"extractor", features::ToJson(s.extractor)},
      {"matcher", features::ToJson(s.matcher)},
      {"vo", vo::ToJson(s.vo)},
      {"motion", motion::ToJson(s.motion)},
      {"mounting",
       {{"pitch_down_rad", s.mounting.pitch_down_rad},
        {"roll_rad", s.mounting.roll_rad},
        {"estimated", s.mounting.estimated}}},
      {"gaze_off_path_median_deg", std::isfinite(s.gaze_off_path_median_deg) ? json(s.gaze_off_path_median_deg)
                                                                             : json(nullptr)},
      {"warnings", s.warnings},
      {"episodes", EpisodesToJson(s.episodes)},
      {"corrections", std::move(corrections)},
      {"frames", FramesToJson(s.frames)},
  };
  if (!s.source.content.empty()) doc["source"]["content_signature"] = ContentSignatureToJson(s.source.content);
  if (!s.vo_feature_log.empty()) doc["vo_feature_log"] = s.vo_feature_log;
  if (!s.id.empty()) doc["session_id"] = s.id;
  return doc;
}

Session SessionFromJson(const nlohmann::json& j, const std::string& where) {
  JsonFields f(j, kWhat, where);
  Session s;
  // Another JSON file given for a session (a simulated walk's walk.json, a
  // calibration, a preset): said as such, not as a missing field.
  if (!f.Has("schema_version"))
    throw Error(kWhat, where,
                "is not an egonav session (it has no schema_version; 'egonav process VIDEO -o DIR' makes "
                "DIR/session.json)");
  s.schema_version = f.Required<int>("schema_version");
  if (s.schema_version > kSessionSchemaVersion)
    throw Error(kWhat, where,
                "schema_version " + std::to_string(s.schema_version) +
                    " is newer than this build of egonav reads (" + std::to_string(kSessionSchemaVersion) +
                    "); update egonav");
  if (s.schema_version < 1) f.Fail("schema_version", "must be >= 1");
  // Files are read into the current layout; versions 2 and 3 only added optional fields.
  s.schema_version = kSessionSchemaVersion;
  f.Optional("egonav_version", s.egonav_version);
  f.Optional("session_id", s.id);

  {
    JsonFields src(f.Object("source"), kWhat, where, "source.");
    s.source.path = src.Required<std::string>("path");
    s.source.width = src.Required<int>("width");
    s.source.height = src.Required<int>("height");
    s.source.fps = src.Required<double>("fps");
    s.source.frame_count = src.Required<int64_t>("frame_count");
    src.Optional("rotation_deg", s.source.rotation_deg);
    src.Optional("fingerprint", s.source.fingerprint);
    if (src.Has("content_signature"))
      s.source.content = ContentSignatureFromJson(src.Object("content_signature"), s.source.frame_count, where);
    src.RejectUnknown();
    if (s.source.width < 0 || s.source.height < 0) src.Fail("width", "and height must be >= 0");
    if (!(s.source.fps >= 0)) src.Fail("fps", "must be >= 0");
    if (s.source.frame_count < 0) src.Fail("frame_count", "must be >= 0");
    if (s.source.rotation_deg % 90 != 0 || s.source.rotation_deg < 0 || s.source.rotation_deg >= 360)
      src.Fail("rotation_deg", "must be 0, 90, 180 or 270");
  }
  const json& camera = f.Object("camera");
  s.camera = Nested("camera", where, [&] { return geometry::CameraFromJson(camera, kWhat, where); });
  const json& extractor = f.Object("extractor");
  s.extractor = Nested("extractor", where, [&] { return features::ExtractorOptionsFromJson(extractor, where); });
  const json& matcher = f.Object("matcher");
  s.matcher = Nested("matcher", where, [&] { return features::MatcherOptionsFromJson(matcher, where); });
  const json& vo_json = f.Object("vo");
  s.vo = Nested("vo", where, [&] { return vo::VoOptionsFromJson(vo_json, where); });
  // Sessions written before E was polished did not polish: the studio's
  // inlier overlays, recomputed with these options, must match that run.
  if (!vo_json.contains("refine_essential")) s.vo.refine_essential = false;
  const json& motion_json = f.Object("motion");
  s.motion = Nested("motion", where, [&] { return motion::MotionOptionsFromJson(motion_json, where); });
  {
    JsonFields m(f.Object("mounting"), kWhat, where, "mounting.");
    s.mounting.pitch_down_rad = m.Required<double>("pitch_down_rad");
    s.mounting.roll_rad = m.Required<double>("roll_rad");
    s.mounting.estimated = m.Required<bool>("estimated");
    m.RejectUnknown();
  }
  f.Optional("gaze_off_path_median_deg", s.gaze_off_path_median_deg);  // null or absent: unknown (NaN)
  if (f.Has("warnings")) s.warnings = f.Required<std::vector<std::string>>("warnings");
  f.Optional("vo_feature_log", s.vo_feature_log);

  s.frames = FramesFromJson(f.Object("frames"), where);
  const FrameRange span = s.FrameSpan();

  const json& episodes = f.Array("episodes");
  std::set<std::string> ids;
  for (size_t i = 0; i < episodes.size(); ++i) {
    std::string prefix = "episodes[" + std::to_string(i) + "].";
    Episode e = EpisodeFromJson(episodes[i], prefix, where);
    if (!ids.insert(e.id).second)
      throw Error(kWhat, where, "field '" + prefix + "id' repeats the episode id '" + e.id + "'");
    if (e.range.begin < span.begin || e.range.end > span.end)
      throw Error(kWhat, where,
                  "field '" + prefix + "range' [" + std::to_string(e.range.begin) + ", " +
                      std::to_string(e.range.end) + ") lies outside the session's frames [" +
                      std::to_string(span.begin) + ", " + std::to_string(span.end) + ")");
    s.episodes.push_back(std::move(e));
  }
  const json& corrections = f.Array("corrections");
  for (size_t i = 0; i < corrections.size(); ++i) {
    std::string prefix = "corrections[" + std::to_string(i) + "].";
    JsonFields cf(corrections[i], kWhat, where, prefix);
    LabelCorrection c;
    c.range = RangeFromJson(cf.Array("range"), prefix + "range", where);
    c.action = ActionFromJson(cf.Required<json>("action"), prefix + "action", where);
    cf.RejectUnknown();
    // As for episodes: a correction of frames the session does not have (an
    // edit made for another cut, by hand) had loaded, counted and exported nothing.
    if (c.range.begin < span.begin || c.range.end > span.end)
      throw Error(kWhat, where,
                  "field '" + prefix + "range' [" + std::to_string(c.range.begin) + ", " +
                      std::to_string(c.range.end) + ") lies outside the session's frames [" +
                      std::to_string(span.begin) + ", " + std::to_string(span.end) + ")");
    s.corrections.push_back(c);
  }
  f.RejectUnknown();
  return s;
}

namespace {

// Indents every line after the first of a nested dump by `pad`.
void AppendIndented(std::string& out, const std::string& text, const std::string& pad) {
  for (char ch : text) {
    out += ch;
    if (ch == '\n') out += pad;
  }
}

}  // namespace

// The document as WriteJsonFile would pretty-print it, except that each frame
// row is one compact line: a one-value-per-line table of 36000 x 40 cells is
// neither readable nor quick.
std::string SessionDocumentText(const json& doc) {
  // Version first, the bulky frame table last; nlohmann objects sort keys.
  std::vector<std::string> keys = {"schema_version", "egonav_version", "session_id", "source",
                                   "vo_feature_log", "warnings", "episodes", "corrections",
                                   "camera", "extractor", "matcher", "vo",
                                   "motion", "mounting", "gaze_off_path_median_deg"};
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end() && it.key() != "frames") keys.push_back(it.key());
  keys.push_back("frames");
  std::string out = "{\n";
  bool first = true;
  for (const std::string& key : keys) {
    auto it = doc.find(key);
    if (it == doc.end()) continue;
    if (!first) out += ",\n";
    first = false;
    out += ' ';  // appended piece by piece: GCC 12's -Wrestrict misreads " " + std::string
    out += json(key).dump();
    out += ": ";
    if (key != "frames") {
      AppendIndented(out, it.value().dump(1), " ");
      continue;
    }
    const json& frames = it.value();
    out += "{\n  \"columns\": " + frames.at("columns").dump() + ",\n  \"rows\": [";
    const auto& rows = frames.at("rows").get_ref<const json::array_t&>();
    for (size_t k = 0; k < rows.size(); ++k) {
      out += k == 0 ? "\n   " : ",\n   ";
      out += rows[k].dump();
    }
    out += rows.empty() ? "]\n }" : "\n  ]\n }";
  }
  out += "\n}\n";
  return out;
}

void SaveSession(const Session& session, const std::filesystem::path& path) {
  WriteFileAtomic(path, SessionFileText(session, path));
}

std::string SessionFileText(const Session& session, const std::filesystem::path& path) {
  std::string text;
  try {
    json doc = SessionToJson(session);
    if (!session.vo_feature_log.empty()) {
      const fs::path log = fs::absolute(session.vo_feature_log).lexically_normal();
      const bool beside = log.parent_path() == fs::absolute(path).lexically_normal().parent_path();
      doc["vo_feature_log"] = beside ? log.filename().string() : log.string();  // beside: moves with the folder
    }
    text = SessionDocumentText(doc);
  } catch (const nlohmann::json::exception& e) {
    // e.g. a string that is not UTF-8; nothing has been written yet.
    throw Error(kWhat, path.string(), std::string("cannot be saved: ") + e.what());
  }
  return text;
}

void ResolveSessionPaths(Session& s, const std::filesystem::path& session_file) {
  if (!s.vo_feature_log.empty() && fs::path(s.vo_feature_log).is_relative())
    s.vo_feature_log = (fs::absolute(session_file).parent_path() / s.vo_feature_log).lexically_normal().string();
}

Session LoadSession(const std::filesystem::path& path) {
  Session s = SessionFromJson(ReadJsonFile(path, kWhat), path.string());
  ResolveSessionPaths(s, path);
  return s;
}

}  // namespace egonav::dataset
