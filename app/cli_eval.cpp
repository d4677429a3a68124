// egonav eval labels EPISODE_DIR --ground-truth SIM_DIR
// egonav eval relpose PAIRS_FILE --images-root DIR
#include "app/cli_commands.h"
#include "core/pipeline/evaluate.h"

namespace egonav::cli {

void AddEvalLabelsCommand(CLI::App& eval) {
  struct Args {
    pipeline::LabelEvalRequest request;
    std::string labels, ground_truth;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = eval.add_subcommand("labels", "Score labels against ground-truth actions");
  cmd->add_option("EPISODE_DIR", args->labels, "Process output folder or session JSON")->required();
  cmd->add_option("--ground-truth", args->ground_truth,
                  "sim walk folder (actions.csv), an actions CSV, or a session (its final labels: a score against "
                  "corrected labels)")
      ->required();
  cmd->add_option("--preset", args->request.preset, PresetHelp("Relabel with this preset before scoring"));
  AddFieldOption(*cmd, "--segment-iou", args->request.options.segment_iou,
                 "IoU for a segment match",
                 "label evaluation", "segment_iou");
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args] {
    args->request.labels = args->labels;
    args->request.ground_truth = args->ground_truth;
    pipeline::LabelEvalResult result = pipeline::EvaluateLabelsAgainstGroundTruth(args->request);
    PrintResult(args->output, result.ToJson(), result.ToText(), result.warnings);
  });
}

void AddEvalCommand(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Measure labels and relative poses against ground truth");
  eval->require_subcommand(1);
  AddEvalLabelsCommand(*eval);
  AddEvalRelposeCommand(*eval);
}

}  // namespace egonav::cli
