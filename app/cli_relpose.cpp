// egonav eval relpose PAIRS_FILE --images-root DIR: two-view pose accuracy (AUC@5/10/20).
#include <cstdio>

#include "app/cli_commands.h"
#include "core/util/text.h"
#include "core/vo/relpose_eval.h"

namespace egonav::cli {

void AddEvalRelposeCommand(CLI::App& eval) {
  struct Args {
    std::string pairs, images_root;
    pipeline::ProcessOptions options;  // features and matcher
    vo::RelPoseOptions relpose;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  args->options.extractor.type = "sift";
  args->options.extractor.max_keypoints = -1;  // two-view benchmarks use every keypoint
  CLI::App* cmd = eval.add_subcommand("relpose", "Relative pose on image pairs with ground truth");
  cmd->add_option("PAIRS_FILE", args->pairs, "Pairs with ground truth (name0 name1 rot0 rot1 K0 K1 T_0to1)")
      ->required();
  cmd->add_option("--images-root", args->images_root, "Folder the image names are relative to")->required();
  AddFieldOption(*cmd, "--ransac", args->relpose.method, "ransac or magsac", "relpose options", "method");
  AddFieldOption(*cmd, "--ransac-threshold", args->relpose.threshold_px,
                 "Epipolar threshold, pixels",
                 "relpose options", "threshold_px");
  AddFieldOption(*cmd, "--confidence", args->relpose.confidence, "RANSAC confidence", "relpose options", "confidence");
  AddOffFlag(*cmd, "--no-refine", args->relpose.refine, "Keep RANSAC's best-sample pose (no polishing on the inliers)");
  AddFeatureFlags(*cmd, args->options);
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args] {
    auto extractor = pipeline::CreateExtractor(args->options);
    auto matcher = pipeline::CreateMatcher(args->options);
    auto pairs = vo::ReadRelPosePairs(args->pairs);
    vo::RelPoseReport report = vo::EvaluateRelativePose(pairs, args->images_root, *extractor, *matcher,
                                                        args->relpose, MakeProgress(args->output));
    nlohmann::json j = vo::ToJson(report);
    j["features"] = extractor->Name();
    j["matcher"] = matcher->Name();
    char text[512];
    std::snprintf(text, sizeof(text),
                  "%s + %s on %s: AUC@5/10/20 = %.1f / %.1f / %.1f, median rotation error %.2f deg, "
                  "median translation error %.2f deg, sign flips %d, failures %d\n",
                  extractor->Name().c_str(), matcher->Name().c_str(),
                  CountOf(static_cast<int64_t>(report.rows.size()), "pair").c_str(), report.auc5,
                  report.auc10, report.auc20, report.median_rot_err_deg, report.median_t_err_deg,
                  report.sign_flips, report.failures);
    PrintResult(args->output, j, text);
  });
}

}  // namespace egonav::cli
