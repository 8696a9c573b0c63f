// `binpick fit-criterion DIR... --out model.json [--folds F] [--l2 L]`: fits the
// `learned` criterion to the executed candidates of --evaluate-all runs, reports its
// cross-validation by pile, and writes the model (used as --criteria learned:model.json).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/io/output_file.h"
#include "eval/stats/learned_model.h"

namespace binpick::eval::cli {
namespace {

// The factory is registered with the command, so every command sees learned:PATH.
[[maybe_unused]] const bool learned_registered = [] {
  RegisterLearnedCriterion();
  return true;
}();

struct FitArgs {
  std::vector<std::string> dirs;
  std::string out;
  int folds = 5;
  double l2 = 1.0;
};

void RunFit(const FitArgs& args) {
  const std::vector<CandidateSample> samples = CollectCandidateSamples(args.dirs);
  const nlohmann::ordered_json cv = CrossValidateByPile(samples, args.folds, args.l2);
  const core::LogisticModel model = FitLogisticModel(samples, args.l2);
  nlohmann::ordered_json out = LogisticModelToJson(model);
  out["training"] = {{"runs", args.dirs},
                     {"samples", static_cast<std::int64_t>(samples.size())},
                     {"l2", args.l2}};
  out["cross_validation"] = cv;
  WriteFileAtomically(args.out, out.dump(2) + "\n");
  std::printf("%s\n", nlohmann::ordered_json{{"cross_validation", cv}}.dump().c_str());
}

void SetupFit(CLI::App& app) {
  auto args = std::make_shared<FitArgs>();
  app.add_option("dirs", args->dirs, "Folders of --evaluate-all runs (trials.jsonl)")
      ->required();
  app.add_option("--out", args->out, "Model file to write (JSON)")->required();
  AddIntOption(app, "--folds", &args->folds, IntBetween(2, 1000),
               "Cross-validation folds by pile (default 5)");
  AddNumberOption(app, "--l2", &args->l2, AtLeast(0.0),
                  "L2 penalty on the standardised weights (default 1)");
  app.callback([args] { RunFit(*args); });
}

}  // namespace
BINPICK_REGISTER_COMMAND(fit_criterion, "fit-criterion",
                         "Fit the learned criterion to --evaluate-all runs (cross-validated "
                         "by pile)",
                         SetupFit);
}  // namespace binpick::eval::cli
