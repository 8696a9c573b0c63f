// `binpick merge DIR... --out DIR`: the shards of one `binpick trials --shard I/K` run
// merged into what the unsharded run would have written (see eval/merge.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "eval/cli/command_registry.h"
#include "eval/cli/options.h"
#include "eval/run/merge.h"
#include "eval/stats/summary.h"

namespace binpick::eval::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

void SetupMerge(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  app.add_option("inputs", args->inputs,
                 "Run folders of the shards (each with run.json and trials.jsonl)")
      ->required();
  AddOutputFolder(app, &args->out, "Folder for the merged trials.jsonl, summary.json, summary.csv")
      ->required();
  app.callback([args] {
    const nlohmann::ordered_json summary = MergeRuns(args->inputs, args->out);
    std::fputs(FormatSummaryTable(summary).c_str(), stdout);
    std::printf("merged %zu folders into %s/summary.json\n", args->inputs.size(),
                args->out.c_str());
  });
}

}  // namespace
BINPICK_REGISTER_COMMAND(merge, "merge",
                         "Merge the shards of a trials run into the unsharded run's files",
                         SetupMerge);
}  // namespace binpick::eval::cli
