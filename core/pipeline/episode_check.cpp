#include "core/pipeline/episode_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>

#include "core/util/error.h"
#include "core/util/text.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

std::vector<fs::path> AlohaEpisodeFiles(const std::vector<fs::path>& inputs) {
  std::vector<fs::path> files;
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (!fs::exists(input, ec)) throw Error("episodes", input.string(), "does not exist");
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    std::vector<fs::path> inside;
    for (fs::directory_iterator it(input, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".hdf5" && it->is_regular_file(ec)) inside.push_back(it->path());
    if (inside.empty()) {
      // An export's own folder: its episodes are in hdf5/, which is said.
      if (fs::is_directory(input / "hdf5", ec))
        throw Error("episodes", input.string(),
                    "folder holds no .hdf5 files (an export folder? its episodes are in " + (input / "hdf5").string() +
                        ")");
      throw Error("episodes", input.string(), "folder holds no .hdf5 files");
    }
    std::sort(inside.begin(), inside.end());
    files.insert(files.end(), inside.begin(), inside.end());
  }
  return files;
}

namespace {

// `progress` is reported at every image as (files done, files); cancelling it throws Cancelled.
EpisodeCheck CheckOne(const fs::path& file, const std::string& camera, const Progress& progress, int64_t done,
                      int64_t files) {
  EpisodeCheck check;
  check.path = file;
  try {
    check.episode = dataset::ReadAlohaEpisode(file, camera);
    const dataset::AlohaEpisode& e = *check.episode;
    // Every image decodes (JPEG rows, 8-bit pixels): ACT-style loaders read
    // a random step, so one bad row fails training mid-run, not at the
    // start (the first and the last alone had been read).
    dataset::AlohaImageReader images(file, camera);
    for (int64_t sample = 0; sample < e.num_samples; ++sample) {
      progress.Update("episodes", done, files);
      images.Read(sample);
    }
  } catch (const Cancelled&) {
    throw;
  } catch (const Error& e) {
    check.episode.reset();
    check.error = e.what();
    return check;
  } catch (const std::bad_alloc&) {  // a shape no memory holds: one file, not the whole listing
    check.episode.reset();
    check.error = "its datasets' shapes are too large to read (out of memory)";
    return check;
  }
  const dataset::AlohaEpisode& e = *check.episode;
  bool finite = true;
  if (!e.base_action.empty()) {
    check.linear_min_m_s = check.linear_max_m_s = e.base_action[0][0];
    check.angular_min_rad_s = check.angular_max_rad_s = e.base_action[0][1];
  }
  for (const auto& [linear, angular] : e.base_action) {
    finite = finite && std::isfinite(linear) && std::isfinite(angular);
    check.linear_min_m_s = std::min(check.linear_min_m_s, linear);
    check.linear_max_m_s = std::max(check.linear_max_m_s, linear);
    check.angular_min_rad_s = std::min(check.angular_min_rad_s, angular);
    check.angular_max_rad_s = std::max(check.angular_max_rad_s, angular);
  }
  if (!finite) check.warnings.push_back("base_action holds non-finite values");
  auto all_finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!all_finite(e.qpos)) check.warnings.push_back("/observations/qpos holds non-finite values");
  if (!all_finite(e.action)) check.warnings.push_back("/action holds non-finite values");
  if (Trimmed(e.instruction).empty()) check.warnings.push_back("no instruction (a language-conditioned policy needs one)");
  if (e.num_samples == 0) check.warnings.push_back("holds no samples");
  if (e.sim) check.warnings.push_back("sim = True (recorded in simulation)");
  return check;
}

std::string Shape(const dataset::AlohaEpisode& e) {
  return std::to_string(e.image_height) + "x" + std::to_string(e.image_width) + "x" + std::to_string(e.image_channels);
}

// The mean of each qpos joint over an episode's samples.
std::vector<double> MeanPose(const dataset::AlohaEpisode& e) {
  std::vector<double> mean(static_cast<size_t>(e.qpos_dim), 0.0);
  if (e.qpos_dim <= 0 || e.qpos.empty()) return mean;
  const size_t rows = e.qpos.size() / static_cast<size_t>(e.qpos_dim);
  for (size_t r = 0; r < rows; ++r)
    for (size_t j = 0; j < mean.size(); ++j) mean[j] += e.qpos[r * mean.size() + j] / static_cast<double>(rows);
  return mean;
}

// Human episodes hold the arms still at one rest pose (qpos and /action); a
// pose other than the robot's, or than another human episode's, gives a
// policy a feature that tells the two sources apart. Said on the human
// (egonav) file, against the first robot file, or else the first egonav one.
void CheckArmRestPoses(std::vector<EpisodeCheck>& checks) {
  constexpr double kToleranceRad = 0.05;
  auto first_of = [&](bool ours) {
    return std::find_if(checks.begin(), checks.end(), [&](const EpisodeCheck& c) {
      return c.episode && c.episode->egonav_episode_id.empty() != ours && c.episode->qpos_dim > 0;
    });
  };
  const auto robot = first_of(false), human = first_of(true);
  const auto reference = robot != checks.end() ? robot : human;
  if (reference == checks.end()) return;
  const std::vector<double> pose = MeanPose(*reference->episode);
  for (EpisodeCheck& check : checks) {
    if (!check.episode || check.episode->egonav_episode_id.empty() || &check == &*reference) continue;
    if (check.episode->qpos_dim != reference->episode->qpos_dim) continue;  // said above
    const std::vector<double> own = MeanPose(*check.episode);
    size_t worst = 0;
    for (size_t j = 1; j < own.size(); ++j)
      if (std::abs(own[j] - pose[j]) > std::abs(own[worst] - pose[worst])) worst = j;
    const double off = own.empty() ? 0.0 : std::abs(own[worst] - pose[worst]);
    if (off <= kToleranceRad) continue;
    char text[320];
    std::snprintf(text, sizeof text,
                  "arm rest pose %.2f rad off %s's in qpos[%zu]%s", off, reference->path.filename().string().c_str(),
                  worst,
                  robot != checks.end() ? " (the robot's: export with --arm-rest-from that file, so that both "
                                          "sources share its statistics)"
                                        : " (episodes exported with other --arm-rest-from files)");
    check.warnings.push_back(text);
  }
}

// egonav's episodes say the rate they were sampled at (robot files do not):
// one at another rate than the first egonav file's gives a policy steps of
// another length.
void CheckEgonavRates(std::vector<EpisodeCheck>& checks) {
  const auto first = std::find_if(checks.begin(), checks.end(),
                                  [](const EpisodeCheck& c) { return c.episode && c.episode->egonav_rate_hz > 0; });
  if (first == checks.end()) return;
  const double rate = first->episode->egonav_rate_hz;
  for (EpisodeCheck& check : checks) {
    if (!check.episode || &check == &*first) continue;
    const double own = check.episode->egonav_rate_hz;
    if (!(own > 0) || std::abs(own - rate) <= 1e-9) continue;
    check.warnings.push_back("sampled at " + RateText(own) + " (" + first->path.filename().string() + ": " +
                             RateText(rate) + "): one step spans another time");
  }
}

}  // namespace

std::vector<EpisodeCheck> CheckAlohaEpisodes(const std::vector<fs::path>& files, const std::string& camera,
                                             const Progress& progress) {
  std::vector<EpisodeCheck> checks;
  const auto total = static_cast<int64_t>(files.size());
  for (const fs::path& file : files) {
    progress.Update("episodes", static_cast<int64_t>(checks.size()), total);
    checks.push_back(CheckOne(file, camera, progress, static_cast<int64_t>(checks.size()), total));
  }
  progress.Update("episodes", total, total);
  // A training set is loaded with one configuration: what differs from the first file breaks or skews it.
  const auto first = std::find_if(checks.begin(), checks.end(), [](const EpisodeCheck& c) { return c.episode; });
  if (first == checks.end()) return checks;
  const dataset::AlohaEpisode& a = *first->episode;
  const std::string versus = " (" + first->path.filename().string() + ": ";
  for (EpisodeCheck& check : checks) {
    if (!check.episode || &check == &*first) continue;
    const dataset::AlohaEpisode& b = *check.episode;
    if (b.cameras != a.cameras) {
      std::string names;
      for (const std::string& c : a.cameras) names += (names.empty() ? "" : ", ") + c;
      check.warnings.push_back("other cameras than the first file" + versus + names + ")");
    }
    if (Shape(b) != Shape(a)) check.warnings.push_back("images " + Shape(b) + versus + Shape(a) + ")");
    if (b.qpos_dim != a.qpos_dim || b.action_dim != a.action_dim)
      check.warnings.push_back("qpos/action " + std::to_string(b.qpos_dim) + "/" + std::to_string(b.action_dim) +
                               " wide" + versus + std::to_string(a.qpos_dim) + "/" + std::to_string(a.action_dim) + ")");
  }
  CheckArmRestPoses(checks);
  CheckEgonavRates(checks);
  return checks;
}

nlohmann::json ToJson(const EpisodeCheck& check) {
  nlohmann::json j = {{"path", check.path.string()}, {"warnings", check.warnings}};
  if (!check.episode) {
    j["error"] = check.error;
    return j;
  }
  const dataset::AlohaEpisode& e = *check.episode;
  j["samples"] = e.num_samples;
  j["cameras"] = e.cameras;
  j["image_shape"] = {e.image_height, e.image_width, e.image_channels};
  j["compress"] = e.compressed;
  j["image_gzip_level"] = e.image_gzip_level;
  j["sim"] = e.sim;
  j["instruction"] = e.instruction;
  j["qpos_dim"] = e.qpos_dim;
  j["action_dim"] = e.action_dim;
  j["base_action_linear_m_s"] = {check.linear_min_m_s, check.linear_max_m_s};
  j["base_action_angular_rad_s"] = {check.angular_min_rad_s, check.angular_max_rad_s};
  j["egonav_episode_id"] = e.egonav_episode_id;
  return j;
}

std::string ToText(const EpisodeCheck& check) {
  if (!check.episode) return check.path.string() + ": cannot be used: " + check.error;
  const dataset::AlohaEpisode& e = *check.episode;
  char ranges[160];
  std::snprintf(ranges, sizeof ranges, "linear %.2f..%.2f m/s, angular %.2f..%.2f rad/s", check.linear_min_m_s,
                check.linear_max_m_s, check.angular_min_rad_s, check.angular_max_rad_s);
  std::string text = check.path.string() + ": " + CountOf(e.num_samples, "sample") + ", ";
  std::string cameras;
  for (const std::string& c : e.cameras) cameras += (cameras.empty() ? "" : "+") + c;
  text += cameras + " " + Shape(e) +
          (e.compressed ? " (JPEG)" : e.image_gzip_level > 0 ? " (gzip " + std::to_string(e.image_gzip_level) + ")" : "") +
          ", qpos " + std::to_string(e.qpos_dim) + ", " + ranges;
  text += e.instruction.empty() ? ", no instruction" : ", \"" + e.instruction + "\"";
  if (!e.egonav_episode_id.empty()) text += " (egonav " + e.egonav_episode_id + ")";
  for (const std::string& w : check.warnings) text += "\n  warning: " + w;
  return text;
}

}  // namespace egonav::pipeline
