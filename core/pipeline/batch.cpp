#include "core/pipeline/batch.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/geometry/camera.h"
#include "core/pipeline/outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/folder_lock.h"
#include "core/util/text.h"
#include "core/video/frame_source.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

void BatchOptions::Check() const {
  if (jobs < 1 || jobs > 64) throw Error("batch options", "jobs", "must be in [1, 64]");
}

nlohmann::json BatchReport::ToJson() const {
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& [input, error] : failures) failed.push_back({{"input", input}, {"error", error}});
  nlohmann::json items = nlohmann::json::array();
  for (const Outcome& o : outcomes) items.push_back({{"input", o.input}, {"output", o.output}, {"result", o.result}});
  nlohmann::json j = {{"processed", processed}, {"skipped", skipped}, {"busy", busy}, {"failed", failed},
                      {"warnings", warnings}, {"items", items}};
  if (cancelled) j["cancelled"] = true;
  return j;
}

namespace {

// A path as typed into a shell: quoted when it holds a space or a quote.
std::string ShellWord(const fs::path& path) {
  const std::string text = path.string();
  if (text.find_first_of(" \t\n'\"$`\\&;|()<>*?[]!~#") == std::string::npos) return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The fingerprint of `input`, "" when it cannot be read (that is the run's
// error to report, not this check's).
std::string FingerprintOrEmpty(const fs::path& input) {
  try {
    std::error_code ec;
    return fs::is_regular_file(input, ec) ? video::FileFingerprint(input) : "";
  } catch (const Error&) {
    return "";
  }
}

// Why a finished output is not `input`'s, or "" when it is. A session knows
// its video by contents (source.fingerprint) and by path: it is the input's
// when the contents agree, wherever the file is now (moved, copied, the
// folder renamed); without a fingerprint (a session from before schema 4, an
// image folder), when the path is the input's or, that being gone, the name
// is. Inputs renamed or replaced since would otherwise be skipped as done
// while the folder holds another video's session.
std::string OtherVideoIn(const nlohmann::json& head, const fs::path& output_dir, const fs::path& input) {
  if (!head.contains("source") || !head["source"].is_object()) return "";
  const fs::path recorded = head["source"].value("path", std::string());
  const std::string recorded_fingerprint = head["source"].value("fingerprint", std::string());
  const std::string input_fingerprint = recorded_fingerprint.empty() ? "" : FingerprintOrEmpty(input);
  if (!input_fingerprint.empty() && input_fingerprint == recorded_fingerprint) return "";
  const bool contents_differ = !input_fingerprint.empty();
  std::error_code ec;
  if (recorded.empty()) return "";
  if (fs::equivalent(recorded, input, ec)) {
    if (!contents_differ) return "";
    return output_dir.string() + " holds the session of an earlier " + input.string() +
           ": the file's contents changed since (another size or bytes), so its labels are not this video's "
           "(use another output folder, or 'egonav process " + ShellWord(input) + " -o " + ShellWord(output_dir) +
           " --overwrite' to redo it alone)";
  }
  if (!contents_differ && !fs::exists(recorded, ec) && recorded.filename() == input.filename()) return "";
  return output_dir.string() + " holds the session of " + recorded.string() +
         ", not of this video (the inputs changed since it was made: use another output folder, or 'egonav process " +
         ShellWord(input) + " -o " + ShellWord(output_dir) + " --overwrite' to redo it alone)";
}

// A value as a person writes it: 0.8, not the float's 0.800000011920929.
std::string ValueText(const nlohmann::json& value) {
  if (!value.is_number_float()) return value.dump();
  char text[32];
  std::snprintf(text, sizeof text, "%g", value.get<double>());
  return text;
}

// The fields of `asked` whose value `recorded` holds otherwise, as
// "kalman_q 0.01 (this batch: 0.005)". Fields `recorded` lacks (a session from
// before they existed) and those in `ignore` are not compared.
std::vector<std::string> DifferingFields(const nlohmann::json& recorded, const nlohmann::json& asked,
                                         const std::set<std::string>& ignore) {
  std::vector<std::string> out;
  if (!recorded.is_object()) return out;
  for (const auto& [field, value] : asked.items()) {
    if (ignore.count(field) || !recorded.contains(field) || recorded[field] == value) continue;
    out.push_back(field + " " + ValueText(recorded[field]) + " (this batch: " + ValueText(value) + ")");
  }
  return out;
}


// The horizontal field of view, in degrees, of intrinsics (a pinhole over
// `width` pixels with focal length `fx` pixels).
double HorizontalFovDeg(double width, double fx) { return 2 * std::atan(width / (2 * fx)) * 180 / M_PI; }

// "camera hfov 67 deg (this batch: 80)" when the session's intrinsics are not
// the ones this batch's --hfov or --calibration gives (a calibration matches
// in either orientation: a phone video is often rotated from the sensor's).
// Compared by field of view, which resizing for VO keeps.
std::optional<std::string> OtherCameraIn(const nlohmann::json& head, const ProcessOptions& options,
                                         const std::optional<geometry::CameraIntrinsics>& calibration) {
  if (!head.contains("camera") || !head["camera"].is_object()) return std::nullopt;
  const nlohmann::json& camera = head["camera"];
  const double width = camera.value("width", 0.0), fx = camera.value("fx", 0.0);
  const double height = camera.value("height", 0.0), fy = camera.value("fy", fx);
  if (!(width > 0 && fx > 0)) return std::nullopt;
  const double recorded = HorizontalFovDeg(width, fx);
  constexpr double kToleranceDeg = 0.05;
  char text[96];
  if (!calibration) {
    // --hfov spans the long side (CameraFromLongSideFov): a portrait
    // session's is across its height.
    if (height > width && fy > 0) {
      const double long_side = HorizontalFovDeg(height, fy);
      if (std::abs(long_side - options.hfov_deg) <= kToleranceDeg) return std::nullopt;
      std::snprintf(text, sizeof text, "camera field of view %.4g deg across the long side (this batch: %.4g)",
                    long_side, options.hfov_deg);
      return std::string(text);
    }
    if (std::abs(recorded - options.hfov_deg) <= kToleranceDeg) return std::nullopt;
    std::snprintf(text, sizeof text, "camera hfov %.4g deg (this batch: %.4g)", recorded, options.hfov_deg);
    return std::string(text);
  }
  const double across = HorizontalFovDeg(calibration->width, calibration->fx);
  const double rotated = HorizontalFovDeg(calibration->height, calibration->fy);
  if (std::abs(recorded - across) <= kToleranceDeg || std::abs(recorded - rotated) <= kToleranceDeg) return std::nullopt;
  std::snprintf(text, sizeof text, "camera hfov %.4g deg (this batch's calibration: %.4g)", recorded, across);
  return std::string(text);
}

// A finished output made with other settings than this batch's (the motion
// preset's values, the extractor's, the matcher's, VO's) is still skipped: it
// may hold tuned labels. Said, naming the first few fields that differ, so
// that a rerun with another preset does not pass for having applied it; ""
// when the settings agree or the file does not say.
std::string OtherSettingsIn(const nlohmann::json& head, const fs::path& output_dir, const fs::path& input,
                            const ProcessOptions& options,
                            const std::optional<geometry::CameraIntrinsics>& calibration, bool feature_log) {
  std::vector<std::string> differences;
  auto compare = [&](const char* object, const nlohmann::json& asked, const std::set<std::string>& ignore) {
    if (!head.contains(object)) return;
    for (const std::string& d : DifferingFields(head[object], asked, ignore))
      differences.push_back(std::string(object) + " " + d);
  };
  compare("motion", motion::ToJson(options.motion), {"name", "notes", "v_unit"});
  compare("extractor", features::ToJson(options.extractor), {});
  compare("matcher", features::ToJson(options.matcher), {});
  // Resolved when the video was read: auto stride 0 is recorded as the stride
  // used, a width above the video's as 0; compared where neither is.
  compare("vo", vo::ToJson(options.vo), {"frame_stride", "process_width_px"});
  if (head.contains("vo") && head["vo"].is_object()) {
    const nlohmann::json& vo = head["vo"];
    const int asked_width = options.vo.process_width_px;
    const int recorded_width = vo.value("process_width_px", 0);
    if (asked_width > 0 && recorded_width > 0 && asked_width != recorded_width)
      differences.push_back("vo process_width_px " + std::to_string(recorded_width) +
                            " (this batch: " + std::to_string(asked_width) + ")");
    if (options.vo.frame_stride > 0 && vo.value("frame_stride", 0) != options.vo.frame_stride)
      differences.push_back("vo frame_stride " + std::to_string(vo.value("frame_stride", 0)) +
                            " (this batch: " + std::to_string(options.vo.frame_stride) + ")");
  }
  // The instruction the batch gives every episode, where the first one has another.
  if (!options.instruction.empty() && head.contains("episodes") && head["episodes"].is_array() &&
      !head["episodes"].empty() && head["episodes"][0].is_object()) {
    const std::string recorded = head["episodes"][0].value("instruction", std::string());
    if (recorded != options.instruction)
      differences.push_back("instruction " + nlohmann::json(recorded).dump() +
                            " (this batch: " + nlohmann::json(options.instruction).dump() + ")");
  }
  if (std::optional<std::string> camera = OtherCameraIn(head, options, calibration)) differences.push_back(*camera);
  // Made with --no-feature-log (or its log removed): the studio cannot show its keypoints and matches.
  if (feature_log) {
    const std::string log = head.value("vo_feature_log", std::string());
    std::error_code ec;
    if (log.empty() || !fs::is_regular_file(output_dir / log, ec))
      differences.push_back("no VO feature log (this batch writes one)");
  }
  if (differences.empty()) return "";
  std::string listed;
  for (size_t i = 0; i < differences.size() && i < 3; ++i) listed += (i ? ", " : "") + differences[i];
  if (differences.size() > 3) listed += " and " + CountOf(static_cast<int64_t>(differences.size() - 3), "more field");
  return "skipped as done, but " + output_dir.string() + " was made with other settings: " + listed +
         "; 'egonav process " + ShellWord(input) + " -o " + ShellWord(output_dir) +
         " --overwrite' with this batch's flags (--preset and the rest) redoes it alone (batch --overwrite "
         "redoes every output)";
}

std::vector<std::pair<fs::path, std::string>> ReadManifest(const fs::path& manifest) {
  std::string text = ReadFileBytes(manifest, "manifest");
  // A byte-order mark (Windows editors write one) is not part of the first path.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::istringstream in(text);
  std::vector<std::pair<fs::path, std::string>> entries;
  std::map<fs::path, int> line_of;  // each input, resolved, and the manifest line that listed it
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    // A comment is a line of its own: "take #2.mp4" is a file name (a '#'
    // anywhere had cut it to "take").
    line = Trimmed(line);  // indented lines too
    if (line.empty() || line[0] == '#') continue;
    std::string path = line, name;
    if (auto tab = line.find('\t'); tab != std::string::npos) {
      path = Trimmed(line.substr(0, tab));
      name = Trimmed(line.substr(tab + 1));
    }
    // An output name is one folder inside -o: "../x" or "/data/x" had written outside it.
    if (!name.empty() && (name == "." || name == ".." || name.find('/') != std::string::npos))
      throw Error("manifest", manifest.string() + ":" + std::to_string(line_no),
                  "output name '" + name + "' must be a folder name inside the output root (no '/', not '.' or '..')");
    fs::path input = fs::path(path).is_absolute() ? fs::path(path) : manifest.parent_path() / path;
    if (!fs::exists(input))
      throw Error("manifest", manifest.string() + ":" + std::to_string(line_no),
                  "input '" + input.string() + "' does not exist");
    // Listed twice, it would be processed twice, into two outputs of one video.
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(input, ec);
    const auto [seen, first_time] = line_of.emplace(ec ? input.lexically_normal() : canonical, line_no);
    if (!first_time)
      throw Error("manifest", manifest.string() + ":" + std::to_string(line_no),
                  "input '" + input.string() + "' is listed twice (line " + std::to_string(seen->second) + ")");
    entries.emplace_back(input, name);
  }
  return entries;
}

fs::path CanonicalOrNormal(const fs::path& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? path.lexically_normal() : canonical;
}

// A finished output folder under the output root and the video its session
// was made from (its head's source path and fingerprint).
struct FinishedOutput {
  std::string folder;
  fs::path recorded;
  std::string fingerprint;
};
// The output folders under `out_root` whose name `wanted` accepts and that hold a session.
std::vector<FinishedOutput> FinishedOutputs(const fs::path& out_root,
                                            const std::function<bool(const std::string&)>& wanted) {
  std::vector<FinishedOutput> finished;
  std::error_code ec;
  for (fs::directory_iterator it(out_root, ec), end; !ec && it != end; it.increment(ec)) {
    if (std::error_code t; !it->is_directory(t) || !wanted(it->path().filename().string())) continue;
    const std::optional<nlohmann::json> head = dataset::ReadSessionHead(it->path() / kSessionFileName);
    if (!head || !head->contains("source") || !(*head)["source"].is_object()) continue;
    const std::string recorded = (*head)["source"].value("path", std::string());
    if (!recorded.empty())
      finished.push_back({it->path().filename().string(), recorded, (*head)["source"].value("fingerprint", std::string())});
  }
  return finished;
}

// Whether a session's recorded video is the file `input` names.
bool SameVideoPath(const fs::path& recorded, const fs::path& input) {
  std::error_code ec;
  return fs::equivalent(recorded, input, ec) || CanonicalOrNormal(recorded) == CanonicalOrNormal(input);
}

// Whether `output` holds the session of another video than `input`, one
// that is still there: a name to pass by rather than fail on. Not when that
// video is gone (moved: the input may be it) or has the input's contents (a
// copy, done already); nor when it is the input itself (replaced since:
// that is refused, see OtherVideoIn).
bool HeldByAnotherVideo(const FinishedOutput& output, const fs::path& input,
                        const std::function<const std::string&()>& input_fingerprint) {
  std::error_code ec;
  if (!fs::exists(output.recorded, ec) || SameVideoPath(output.recorded, input)) return false;
  return output.fingerprint.empty() || output.fingerprint != input_fingerprint();
}

// Output folder names, one per input: the manifest's name, else the folder
// under `out_root` that already holds this input's session, else the input's
// stem. Where stems clash, the first input keeps it and the others are told
// apart by their extension ("walk.mov" -> walk, "walk.mp4" -> walk_mp4),
// then by a number (_2, _3, ...), never taking a name that another input
// has as its own (a "walk_1.mp4" beside two "walk" videos had had its folder
// taken, and could never be processed). Finished outputs keep their names: a
// video added to the list had shifted the names after it, so that each later
// input met another's session and failed. A name whose folder holds the
// session of another video still on disk is passed by in the same way. Two
// outputs named alike by the manifest are an error.
std::vector<std::string> OutputNames(const std::vector<std::pair<fs::path, std::string>>& entries,
                                     const fs::path& source, const fs::path& out_root) {
  std::set<std::string> own, given;
  for (const auto& [input, name] : entries) {
    if (!name.empty() && !given.insert(name).second)
      throw Error("manifest", source.string(), "names the output '" + name + "' twice");
    own.insert(name.empty() ? input.stem().string() : name);
  }
  // The outputs an input without a given name may have: its stem, or its
  // stem told apart ("walk_mp4", "walk_2"). Only their session heads are read.
  std::set<std::string> stems;
  for (const auto& [input, name] : entries)
    if (name.empty()) stems.insert(input.stem().string());
  const auto may_be_named_by_stem = [&](const std::string& folder) {
    for (size_t cut = folder.find('_'); cut != std::string::npos; cut = folder.find('_', cut + 1))
      if (stems.count(folder.substr(0, cut))) return true;
    return stems.count(folder) > 0;
  };
  std::map<fs::path, std::string> folder_of_video;
  std::map<std::string, FinishedOutput> finished_in;
  for (FinishedOutput& f : FinishedOutputs(out_root, may_be_named_by_stem)) {
    folder_of_video.emplace(CanonicalOrNormal(f.recorded), f.folder);
    finished_in.emplace(f.folder, std::move(f));
  }
  std::vector<std::string> kept(entries.size());  // the finished output of an input without a given name
  std::set<std::string> taken;
  const auto free_name = [&](const std::string& folder) { return !given.count(folder) && !taken.count(folder); };
  // Each input's fingerprint (2 MB read), once, and only where a name is in doubt.
  std::map<fs::path, std::string> fingerprints;
  const auto fingerprint_of = [&](const fs::path& input) -> const std::string& {
    const auto [it, fresh] = fingerprints.try_emplace(input);
    if (fresh) it->second = FingerprintOrEmpty(input);
    return it->second;
  };
  // Every input's own output first, by path, so that no other input's
  // content match below takes it: names must come out the same in every
  // shard of a batch, whichever outputs the others have finished.
  std::set<fs::path> listed;
  for (size_t i = 0; i < entries.size(); ++i) {
    listed.insert(CanonicalOrNormal(entries[i].first));
    if (!entries[i].second.empty()) continue;
    const auto it = folder_of_video.find(CanonicalOrNormal(entries[i].first));
    if (it == folder_of_video.end() || !free_name(it->second)) continue;
    kept[i] = it->second;
    taken.insert(it->second);
  }
  // Then a copy or a moved file whose stem's folder holds another video: it
  // may be done under a told-apart name (walk_mp4), known by its contents,
  // in a folder no listed input has by path.
  for (size_t i = 0; i < entries.size(); ++i) {
    const fs::path& input = entries[i].first;
    if (!entries[i].second.empty() || !kept[i].empty()) continue;
    const auto by_stem = finished_in.find(input.stem().string());
    if (by_stem == finished_in.end() || SameVideoPath(by_stem->second.recorded, input)) continue;
    const std::string& fingerprint = fingerprint_of(input);
    if (fingerprint.empty()) continue;
    for (const auto& [folder, output] : finished_in)
      if (output.fingerprint == fingerprint && free_name(folder) && !listed.count(CanonicalOrNormal(output.recorded))) {
        kept[i] = folder;
        taken.insert(folder);
        break;
      }
  }
  // A name whose folder holds another video's session, that video still
  // there but no longer listed (renamed, say): told apart as a clash. Its
  // name free again, an input had been given that folder and failed on it.
  const auto held_by_another = [&](const std::string& folder, const fs::path& input) {
    const auto it = finished_in.find(folder);
    return it != finished_in.end() &&
           HeldByAnotherVideo(it->second, input, [&]() -> const std::string& { return fingerprint_of(input); });
  };
  std::vector<std::string> names;
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& [input, name] = entries[i];
    if (!kept[i].empty()) {
      names.push_back(kept[i]);
      continue;
    }
    std::string chosen = name.empty() ? input.stem().string() : name;
    if (taken.count(chosen) || (name.empty() && held_by_another(chosen, input))) {
      std::string ext = input.extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      const std::string stem = ext.size() > 1 ? chosen + "_" + ext.substr(1) : chosen;
      chosen = stem;
      for (int n = 2; taken.count(chosen) || own.count(chosen) || held_by_another(chosen, input); ++n)
        chosen = stem + "_" + std::to_string(n);
    }
    taken.insert(chosen);
    names.push_back(chosen);
  }
  return names;
}

}  // namespace

std::vector<BatchItem> ListBatchInputs(const fs::path& source, const fs::path& out_root) {
  std::vector<std::pair<fs::path, std::string>> entries;
  if (fs::is_directory(source)) {
    for (const auto& e : fs::directory_iterator(source)) {
      // Hidden files are no videos: macOS writes "._walk.mp4" beside each
      // video copied to a foreign disk, which failed on every rerun.
      if (e.path().filename().string().starts_with('.') || !video::HasVideoExtension(e.path())) continue;
      if (e.is_regular_file()) entries.emplace_back(e.path(), "");
    }
    std::sort(entries.begin(), entries.end());
    if (entries.empty()) {
      // One level of subfolders (day folders), not hidden ones: a hint, not a crawl of a whole disk.
      bool videos_in_subfolders = false;
      std::error_code ec;
      for (fs::recursive_directory_iterator it(source, ec), end; !ec && it != end && !videos_in_subfolders;
           it.increment(ec)) {
        const bool hidden = it->path().filename().string().starts_with('.');
        if (it->is_directory() && (hidden || it.depth() >= 1)) it.disable_recursion_pending();
        videos_in_subfolders = !hidden && it->is_regular_file() && video::HasVideoExtension(it->path());
      }
      throw Error("batch", source.string(),
                  videos_in_subfolders ? "folder contains no video files itself, only in its subfolders (not "
                                         "searched: give each subfolder, or list the videos in a manifest)"
                                       : "folder contains no video files");
    }
  } else if (fs::is_regular_file(source) && video::HasVideoExtension(source)) {
    throw Error("batch", source.string(),
                "is a video; batch takes a folder of videos or a manifest (for one video: egonav process)");
  } else if (fs::is_regular_file(source)) {
    entries = ReadManifest(source);
    if (entries.empty()) throw Error("manifest", source.string(), "lists no inputs");
  } else if (!fs::exists(source)) {
    throw Error("batch", source.string(), "does not exist");
  } else {
    throw Error("batch", source.string(), "is neither a folder nor a manifest file");
  }
  std::vector<BatchItem> items;
  const std::vector<std::string> names = OutputNames(entries, source, out_root);
  for (size_t i = 0; i < entries.size(); ++i) items.push_back({entries[i].first, out_root / names[i]});
  return items;
}

std::vector<BatchItem> SelectShard(const std::vector<BatchItem>& items, int shard_index, int shard_count) {
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw Error("batch", "", "shard must be i/N with 0 <= i < N");
  std::vector<BatchItem> out;
  for (size_t k = 0; k < items.size(); ++k)
    if (static_cast<int>(k % shard_count) == shard_index) out.push_back(items[k]);
  return out;
}

std::pair<int, int> ParseShard(const std::string& text) {
  int i = -1, n = 0, used = 0;
  char slash = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%n", &i, &slash, &n, &used) != 3 || used != static_cast<int>(text.size()) ||
      slash != '/' || n < 1 || i < 0 || i >= n)
    throw Error("batch", "--shard", "expected i/N with 0 <= i < N, got '" + text + "'");
  return {i, n};
}

BatchReport RunBatch(const std::vector<BatchItem>& items, const ProcessOptions& options,
                     const BatchOptions& batch, const Progress& progress) {
  batch.Check();
  options.Check();  // bad options would fail every video alike: once, before any starts
  std::optional<geometry::CameraIntrinsics> calibration;  // a broken file, too
  if (!options.calibration_path.empty()) calibration = geometry::LoadCalibrationJson(options.calibration_path).camera;
  BatchReport report;
  for (const BatchItem& item : items) report.outcomes.push_back({item.input.string(), item.output_dir.string(), ""});
  std::mutex mutex;
  std::atomic<size_t> next{0};
  std::atomic<int64_t> done{0};
  bool warned_unlocked = false;  // under `mutex`
  const int64_t total = static_cast<int64_t>(items.size());
  progress.Update("batch", 0, total);

  auto worker = [&] {
    for (size_t k = next++; k < items.size(); k = next++) {
      if (progress.Cancelled()) return;
      const BatchItem& item = items[k];
      std::error_code root_ec;  // the root holds the lock files (one that cannot be made fails below, as before)
      fs::create_directories(item.output_dir.parent_path(), root_ec);
      const FolderLock folder_lock(item.output_dir);
      if (folder_lock.state() == FolderLock::kBusy) {  // another batch run is processing this video
        std::lock_guard<std::mutex> lock(mutex);
        ++report.busy;
        report.warnings.push_back(item.input.string() + ": another egonav run is processing it into " +
                                  item.output_dir.string() + " (its folder is locked); left to that run");
        report.outcomes[k].result = "busy";
        if (progress.report) progress.report("batch", ++done, total);
        continue;
      }
      // Checked with the folder held: a run that finished it a moment ago is seen.
      bool skipped = !batch.overwrite && IsCompleteOutput(item.output_dir);
      // A video that fails leaves no empty folder of its own behind.
      std::error_code exists_ec;
      const bool made_folder = !fs::exists(item.output_dir, exists_ec) && !exists_ec;
      auto remove_if_empty = [&] {
        std::error_code ec;
        if (made_folder && fs::is_directory(item.output_dir, ec) && fs::is_empty(item.output_dir, ec))
          fs::remove(item.output_dir, ec);
      };
      std::string error;
      std::string settings_warning;
      if (skipped) {  // finished, unless it holds another video's session
        try {  // a field of the wrong type throws; it must not escape this thread
          const std::optional<nlohmann::json> head = dataset::ReadSessionHead(item.output_dir / kSessionFileName);
          if (head) error = OtherVideoIn(*head, item.output_dir, item.input);
          skipped = error.empty();
          if (skipped && head)
            settings_warning = OtherSettingsIn(*head, item.output_dir, item.input, options, calibration,
                                               batch.feature_logs);
        } catch (const std::exception& e) {
          error = (item.output_dir / kSessionFileName).string() + ": cannot be checked against this batch (" +
                  e.what() + "); nothing was changed";
          skipped = false;
          settings_warning.clear();
        }
      }
      if (!skipped && error.empty()) {
        try {
          // Per-video progress is not shown; the batch line counts videos.
          Progress inner{nullptr, progress.cancel};
          ProcessOptions item_options = options;
          // Before minutes of VO, feature log or not: an output root that
          // cannot hold folders had failed each video only once it was done.
          PrepareOutputFolder(item.output_dir);
          if (batch.feature_logs) item_options.feature_log_path = FeatureLogPathFor(item.output_dir / kSessionFileName);
          dataset::Session session = ProcessVideo(item.input, item_options, inner);
          PrepareToReplace(session, item.output_dir);
          WriteProcessOutputs(session, item.output_dir, /*overwrite=*/true);
          std::lock_guard<std::mutex> lock(mutex);
          // What the session says of its video and its output (truncated,
          // VO lost, edits kept aside), not the preset's notes every video repeats.
          for (const std::string& w : session.warnings)
            if (w.rfind(dataset::kMotionWarningPrefix, 0) != 0) report.warnings.push_back(item.input.string() + ": " + w);
        } catch (const egonav::Cancelled&) {
          remove_if_empty();
          return;
        } catch (const std::exception& e) {
          error = e.what();
          remove_if_empty();
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!skipped && folder_lock.state() == FolderLock::kUnavailable && !warned_unlocked) {
        warned_unlocked = true;  // once: every video of the root is alike
        report.warnings.push_back(item.output_dir.parent_path().string() +
                                  ": output folders cannot be locked here (" + folder_lock.lock_file().string() +
                                  "); another run over the same root would process the same videos");
      }
      if (!settings_warning.empty()) report.warnings.push_back(item.input.string() + ": " + settings_warning);
      if (skipped) ++report.skipped;
      else if (error.empty()) ++report.processed;
      else report.failures.emplace_back(item.input.string(), error);
      report.outcomes[k].result = skipped ? "skipped" : error.empty() ? "processed" : "failed";
      if (progress.report) progress.report("batch", ++done, total);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(batch.jobs, std::max<int64_t>(1, total)); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  report.cancelled = progress.Cancelled();
  return report;
}

}  // namespace egonav::pipeline
