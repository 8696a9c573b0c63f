// `binpick report DIR [--embed-images]`: DIR/report.html from a trials output folder (or
// a sweep folder); see eval/report.h.
#include <cstdio>
#include <memory>
#include <string>

#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/report/report.h"

namespace binpick::eval::cli {
namespace {

struct ReportArgs {
  std::string dir;
  bool embed = false;
  int failures = 12;
};

void SetupReport(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  app.add_option("dir", args->dir, "Trials output folder (run.json, trials.jsonl, summary.json)")
      ->required();
  app.add_flag("--embed-images", args->embed,
               "Embed the snapshot pictures as data URIs (one self-contained file)");
  AddIntOption(app, "--failures", &args->failures, NonNegative(),
               "Failed trials listed per outcome (default 12)");
  app.callback([args] {
    ReportOptions options;
    options.embed_images = args->embed;
    options.failures_per_outcome = args->failures;
    for (const std::string& path : WriteReport(args->dir, options)) {
      std::printf("%s\n", path.c_str());
    }
  });
}

}  // namespace
BINPICK_REGISTER_COMMAND(report, "report", "Write DIR/report.html from a trials output folder",
                         SetupReport);
}  // namespace binpick::eval::cli
