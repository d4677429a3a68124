// egonav_tune_preset: relabels saved sessions with a grid of motion-preset
// parameters and scores every combination against the simulator's ground truth
// (dataset::RecomputeAutomaticLabels + motion::EvaluateLabels), without
// re-running VO. Prints one row per combination: mean / min per-frame
// accuracy, sign flips, turn-onset latency (median of the per-walk medians,
// worst per-walk median, latest single onset) and missed onsets, best mean first.
//
//   egonav_tune_preset --preset assets/presets/default.json \
//       --walk /tmp/lq/session1-orb=/tmp/lq/walk1 --walk /tmp/lq/session2-orb=/tmp/lq/walk2 \
//       --grid turn_threshold=0.15,0.2,0.25 --grid path_window_s=0.8,1.0,1.2
//   ... --dump /tmp/frames.csv   # per-frame signals and labels of the base preset, first walk
//   ... --oracle rotation        # VO's rotations replaced by the ground truth's (see Oracle)
//   ... --oracle speed           # VO's speed proxy replaced by the camera's true speed
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/dataset/actions_csv.h"
#include "core/dataset/session.h"
#include "core/geometry/tum.h"
#include "core/motion/label_eval.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/export.h"
#include "core/util/error.h"

namespace {
using namespace egonav;

struct Walk {
  std::string name;
  dataset::Session session;
  std::vector<motion::Action> gt;  // aligned with session.frames (frames without ground truth dropped)
  std::vector<size_t> positions;   // session frame positions that have ground truth
};

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

nlohmann::json ParseValue(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return text;  // a bare word: an enum value
  }
}

// Which measured parts of each step the ground truth replaces (--oracle): how
// much of the label error is VO's, and whose (rotation, translation
// direction, or the speed proxy that the speed gate compares with the walking
// pace). VO's validity flags and keyframe intervals are kept, so only the
// measured values change.
struct Oracle {
  bool rotation = false, direction = false, speed = false;
  bool any() const { return rotation || direction || speed; }
};

// "rotation", "direction", "both" (rotation and direction), "speed", or a
// comma-separated list of these.
Oracle ParseOracle(const std::string& text) {
  Oracle o;
  std::stringstream parts(text);
  for (std::string part; std::getline(parts, part, ',');) {
    if (part == "rotation") o.rotation = true;
    else if (part == "direction") o.direction = true;
    else if (part == "both") o.rotation = o.direction = true;
    else if (part == "speed") o.speed = true;
    else
      throw Error("tune", "--oracle", "expected rotation, direction, both or speed (or a list), not '" + part + "'");
  }
  return o;
}

// Ground-truth camera poses (T_world_cam, optical frame) indexed by video frame.
void ApplyOracle(dataset::Session& session, const std::vector<geometry::TimedPose>& truth, Oracle oracle) {
  for (dataset::FrameRecord& f : session.frames) {
    const int64_t k = f.index;
    if (k < 1 || k >= static_cast<int64_t>(truth.size())) continue;
    const Eigen::Isometry3d& prev = truth[k - 1].world_from_cam;
    const Eigen::Isometry3d& cur = truth[k].world_from_cam;
    if (oracle.rotation && f.motion.rotation_valid) f.motion.prev_R_curr = prev.linear().transpose() * cur.linear();
    const Eigen::Vector3d step = prev.linear().transpose() * (cur.translation() - prev.translation());
    if (oracle.direction && f.motion.translation_valid && step.norm() > 1e-9) f.motion.direction_in_prev = step.normalized();
    // The gate divides by the session's median, so any unit will do: m/s x 100.
    if (oracle.speed && f.motion.parallax_rate_px_s > 0 && f.motion.dt_s > 0)
      f.motion.parallax_rate_px_s = std::max(1e-6, 100 * step.norm() / f.motion.dt_s);
  }
}

Walk LoadWalk(const std::string& spec, Oracle oracle) {
  auto eq = spec.find('=');
  if (eq == std::string::npos) throw Error("tune", spec, "expected SESSION=GROUND_TRUTH_FOLDER");
  Walk w;
  w.name = spec.substr(0, eq);
  w.session = pipeline::LoadSessionFrom(spec.substr(0, eq));
  if (oracle.any())
    ApplyOracle(w.session, geometry::ReadTum(spec.substr(eq + 1) + "/groundtruth.tum"), oracle);
  std::map<int64_t, motion::Action> gt;
  for (const dataset::ActionRow& row : dataset::ReadActionsCsv(spec.substr(eq + 1) + "/actions.csv"))
    gt[row.frame] = row.action;
  for (size_t p = 0; p < w.session.frames.size(); ++p) {
    auto it = gt.find(w.session.frames[p].index);
    if (it == gt.end()) continue;
    w.positions.push_back(p);
    w.gt.push_back(it->second);
  }
  return w;
}

struct Score {
  std::string label;
  double mean_acc = 0, min_acc = 1;
  int64_t flips = 0, missed = 0, onsets = 0;
  double worst_onset_median = -1e9, median_of_medians = 0;
  int64_t worst_onset = 0;  // latest single onset over all walks, frames
  std::vector<double> accs;
};

motion::LabelEvaluation Evaluate(Walk& w, const motion::MotionOptions& o) {
  w.session.motion = o;
  dataset::RecomputeAutomaticLabels(w.session);
  std::vector<motion::Action> pred;
  for (size_t p : w.positions) pred.push_back(w.session.frames[p].signals.action);
  return motion::EvaluateLabels(pred, w.gt);
}

void Dump(Walk& w, const motion::MotionOptions& o, const std::string& path) {
  motion::LabelEvaluation e = Evaluate(w, o);
  std::ofstream out(path);
  out << "frame,t_s,gt,pred,status,parallax_px,inliers,v_raw,v_filtered,w_camera,w_raw,w_filtered,translating\n";
  for (size_t i = 0; i < w.positions.size(); ++i) {
    const dataset::FrameRecord& f = w.session.frames[w.positions[i]];
    out << f.index << ',' << f.t_s << ',' << motion::ToString(w.gt[i]) << ',' << motion::ToString(f.signals.action)
        << ',' << vo::ToString(f.vo.status) << ',' << f.vo.parallax_px << ',' << f.vo.inliers << ','
        << f.signals.v_raw << ',' << f.signals.v_filtered << ',' << f.signals.w_camera << ',' << f.signals.w_raw
        << ',' << f.signals.w_filtered << ',' << f.signals.translating << '\n';
  }
  std::fprintf(stderr, "dumped %s: accuracy %.1f %%\n", path.c_str(), 100 * e.accuracy);
  for (const std::string& warning : w.session.warnings) std::fprintf(stderr, "  warning: %s\n", warning.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Relabel saved sessions with a grid of motion-preset parameters, score against ground truth"};
  std::string preset = "default";
  std::vector<std::string> walk_specs, grid_specs;
  std::string dump, oracle;
  int top = 20;
  bool per_walk = false;
  app.add_option("--preset", preset, "Base preset: a name in assets/presets or a JSON file")->capture_default_str();
  app.add_option("--walk", walk_specs, "SESSION_FOLDER=SIM_WALK_FOLDER (repeat)")->required();
  app.add_option("--grid", grid_specs, "FIELD=V1,V2,... (repeat; the cartesian product is scored)");
  app.add_option("--top", top, "Rows to print")->capture_default_str();
  app.add_flag("--per-walk", per_walk, "Print each walk's accuracy too");
  app.add_option("--dump", dump, "Per-frame CSV of the base preset on the first walk");
  app.add_option("--oracle", oracle,
                 "Replace VO's rotations, directions, both, or its speed proxy (speed; a list: both,speed) by the "
                 "walk's groundtruth.tum: the label error left is the motion stage's");
  CLI11_PARSE(app, argc, argv);
  try {
    const motion::MotionOptions base = pipeline::LoadPreset(preset);
    std::vector<Walk> walks;
    for (const std::string& s : walk_specs) walks.push_back(LoadWalk(s, ParseOracle(oracle)));
    if (!dump.empty()) Dump(walks.front(), base, dump);
    std::vector<Axis> axes;
    for (const std::string& g : grid_specs) {
      auto eq = g.find('=');
      if (eq == std::string::npos) throw Error("tune", g, "expected FIELD=V1,V2,...");
      Axis a{g.substr(0, eq), {}};
      std::string rest = g.substr(eq + 1);
      for (size_t start = 0;;) {
        size_t comma = rest.find(',', start);
        a.values.push_back(rest.substr(start, comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      axes.push_back(a);
    }
    size_t combos = 1;
    for (const Axis& a : axes) combos *= a.values.size();
    std::vector<Score> scores;
    for (size_t c = 0; c < combos; ++c) {
      nlohmann::json j = motion::ToJson(base);
      Score s;
      size_t rest = c;
      for (const Axis& a : axes) {
        const std::string& v = a.values[rest % a.values.size()];
        rest /= a.values.size();
        j[a.key] = ParseValue(v);
        s.label += a.key + "=" + v + " ";
      }
      if (s.label.empty()) s.label = base.name;
      motion::MotionOptions o = motion::MotionOptionsFromJson(j, "grid point");
      std::vector<double> medians;
      for (Walk& w : walks) {
        motion::LabelEvaluation e = Evaluate(w, o);
        s.accs.push_back(e.accuracy);
        s.mean_acc += e.accuracy / static_cast<double>(walks.size());
        s.min_acc = std::min(s.min_acc, e.accuracy);
        s.flips += e.sign_flips;
        s.missed += e.missed_turn_onsets;
        s.onsets += e.turn_onsets;
        if (e.onset_latency_max_frames) s.worst_onset = std::max(s.worst_onset, *e.onset_latency_max_frames);
        if (e.onset_latency_median_frames) {
          medians.push_back(*e.onset_latency_median_frames);
          s.worst_onset_median = std::max(s.worst_onset_median, *e.onset_latency_median_frames);
        }
      }
      if (!medians.empty()) {
        std::sort(medians.begin(), medians.end());
        s.median_of_medians = medians[medians.size() / 2];
      }
      scores.push_back(s);
    }
    std::stable_sort(scores.begin(), scores.end(), [](const Score& a, const Score& b) { return a.mean_acc > b.mean_acc; });
    std::printf("%7s %7s %5s %7s %7s %7s %9s  %s\n", "mean%", "min%", "flips", "onset50", "onsetmx", "latest", "missed",
                "parameters");
    for (size_t i = 0; i < scores.size() && static_cast<int>(i) < top; ++i) {
      const Score& s = scores[i];
      std::printf("%7.2f %7.2f %5lld %7.1f %7.1f %7lld %4lld/%-4lld  %s", 100 * s.mean_acc, 100 * s.min_acc,
                  static_cast<long long>(s.flips), s.median_of_medians, s.worst_onset_median,
                  static_cast<long long>(s.worst_onset),
                  static_cast<long long>(s.missed), static_cast<long long>(s.onsets), s.label.c_str());
      if (per_walk)
        for (double a : s.accs) std::printf(" %.1f", 100 * a);
      std::printf("\n");
    }
    return 0;
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
