// `binpick rank DIR [--criteria A,B,...] [--json FILE]`: scores ranking criteria offline
// on the candidates of a `binpick trials --evaluate-all K` run (eval/offline_ranking.h).
#include <cstdio>
#include <memory>
#include <string>

#include "core/errors.h"
#include "eval/cli/command_registry.h"
#include "eval/stats/offline_ranking.h"
#include "eval/io/output_file.h"
#include "eval/stats/summary.h"
#include "eval/run/trial_runner.h"

namespace binpick::eval::cli {
namespace {

struct RankArgs {
  std::string dir;
  std::string criteria;  // "": the run's own criteria (run.json)
  std::string json_out;
};

void SetupRank(CLI::App& app) {
  auto args = std::make_shared<RankArgs>();
  app.add_option("dir", args->dir, "Folder of an --evaluate-all run (trials.jsonl, run.json)")
      ->required();
  app.add_option("--criteria", args->criteria,
                 "Criteria A,B,... to score (default: the run's); any registered criterion");
  app.add_option("--json", args->json_out, "Also write the ranking as JSON to this file");
  app.callback([args] {
    std::vector<std::string> criteria;
    if (args->criteria.empty()) {
      const std::string run = args->dir + "/run.json";
      criteria = ParseRunInfo(ReadFileOrThrow(run), run).criteria;
    } else {
      criteria = ParseCriteriaList(args->criteria);
    }
    const nlohmann::ordered_json ranking = RankRunFolder(args->dir, criteria);
    if (!args->json_out.empty()) WriteFileAtomically(args->json_out, ranking.dump(2) + "\n");
    std::fputs(FormatRankTable(ranking).c_str(), stdout);
  });
}

}  // namespace
BINPICK_REGISTER_COMMAND(rank, "rank",
                         "Score ranking criteria offline on an --evaluate-all run's candidates",
                         SetupRank);
}  // namespace binpick::eval::cli
