#include "eval/stats/offline_ranking.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/run/evaluate_all.h"
#include "eval/run/run_folder.h"
#include "eval/io/output_file.h"
#include "io/silhouette_io.h"
#include "eval/stats/candidate_evaluation.h"
#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

OrderedJson Rate(std::int64_t successes, std::int64_t n) {
  if (n == 0) return OrderedJson{{"success_rate", nullptr}, {"wilson95", nullptr}};
  const Interval w = WilsonInterval(successes, n);
  return OrderedJson{{"success_rate", static_cast<double>(successes) / static_cast<double>(n)},
                     {"wilson95", {w.lo, w.hi}}};
}

// Per trial index, the evaluation its carrier record holds (the run's first
// criterion's); *k is the largest K of the run. Throws naming `file` for a trial without one.
std::vector<Evaluation> ReadEvaluations(const std::vector<TrialRecord>& records,
                                        const std::string& file, int* k) {
  std::map<std::int64_t, const TrialRecord*> carrier;
  std::map<std::int64_t, bool> seen;
  for (const TrialRecord& r : records) {
    seen[r.index] = true;
    const auto it = r.details.find("evaluate_all");
    if (it != r.details.end() && it->contains("grasps")) {
      carrier[r.index] = &r;
      *k = std::max(*k, it->value("k", 0));
    }
  }
  for (const auto& [index, unused] : seen) {
    core::ThrowUnless(carrier.count(index) == 1,
                      file + ": trial " + std::to_string(index) +
                          " has no candidate evaluation (details.evaluate_all.grasps): rank "
                          "needs a run made with binpick trials --evaluate-all K");
  }
  std::vector<Evaluation> evaluations;
  for (const auto& [index, record] : carrier) evaluations.push_back(ReadEvaluation(*record, file));
  return evaluations;
}

// One criterion's statistics over the evaluations, summed trial by trial.
class CriterionTally {
 public:
  explicit CriterionTally(int k)
      : k_(k), prec_trials_(static_cast<size_t>(k), 0), prec_sum_(static_cast<size_t>(k), 0.0) {}

  void Add(const Evaluation& e, const core::Criterion& criterion) {
    core::RankingContext context(e.silhouette, e.grasper);
    context.seed = core::RankingSeed(e.seed, e.index);  // as the trial ranked online
    std::vector<double> scores;
    for (const core::Grasp& g : e.grasps) scores.push_back(criterion.score(g, context));
    std::vector<size_t> order(scores.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&scores](size_t a, size_t b) { return scores[a] > scores[b]; });
    AddFirstChoice(e, order);
    AddPrecision(e, order);
    AddCorrelation(e, scores);
  }

  OrderedJson ToJson() const {
    OrderedJson first = {{"evaluated", evaluated_}, {"unknown", unknown_}, {"successes", successes_}};
    first.update(Rate(successes_, evaluated_));
    OrderedJson precision = OrderedJson::array();
    for (int j = 0; j < k_; ++j) {
      const auto t = prec_trials_[static_cast<size_t>(j)];
      precision.push_back({{"k", j + 1},
                           {"trials", t},
                           {"precision", t > 0 ? OrderedJson(prec_sum_[static_cast<size_t>(j)] /
                                                             static_cast<double>(t))
                                               : OrderedJson(nullptr)}});
    }
    return {{"first_choice", first},
            {"precision_at_k", precision},
            {"rank_correlation",
             {{"spearman_mean", rho_trials_ > 0
                                    ? OrderedJson(rho_sum_ / static_cast<double>(rho_trials_))
                                    : OrderedJson(nullptr)},
              {"trials", rho_trials_}}}};
  }

 private:
  // Its first choice among its k best feasible grasps, as the run chose it: all k with
  // occupied landing zones is a known failure (no_grasp).
  void AddFirstChoice(const Evaluation& e, const std::vector<size_t>& order) {
    std::optional<int> first;  // 1/0 known, nullopt unknown
    int walked = 0;
    for (size_t g : order) {
      if (!e.feasible[g]) continue;
      if (walked++ == k_) break;
      if (e.success[g] < 0) {
        ++unknown_;
        return;
      }
      if (e.admissible[g]) {
        first = e.success[g];
        break;
      }
    }
    ++evaluated_;  // no admissible feasible grasp at all: a known failure (no_grasp).
    successes_ += first.value_or(0);
  }

  // Precision at k over its k best feasible grasps.
  void AddPrecision(const Evaluation& e, const std::vector<size_t>& order) {
    std::vector<size_t> best;
    for (size_t g : order) {
      if (e.feasible[g]) best.push_back(g);
      if (static_cast<int>(best.size()) == k_) break;
    }
    int hits = 0;
    for (size_t j = 0; j < best.size(); ++j) {
      if (e.success[best[j]] < 0) break;
      hits += e.success[best[j]];
      prec_trials_[j] += 1;
      prec_sum_[j] += static_cast<double>(hits) / static_cast<double>(j + 1);
    }
  }

  // Rank correlation of score with success over the executed candidates.
  void AddCorrelation(const Evaluation& e, const std::vector<double>& scores) {
    std::vector<double> x, y;
    for (size_t g = 0; g < e.grasps.size(); ++g) {
      if (e.success[g] >= 0 && e.admissible[g]) {
        x.push_back(scores[g]);
        y.push_back(e.success[g]);
      }
    }
    if (const auto rho = SpearmanRho(x, y)) {
      rho_sum_ += *rho;
      ++rho_trials_;
    }
  }

  int k_;
  std::int64_t evaluated_ = 0, unknown_ = 0, successes_ = 0;
  std::vector<std::int64_t> prec_trials_;
  std::vector<double> prec_sum_;
  double rho_sum_ = 0.0;
  std::int64_t rho_trials_ = 0;
};

}  // namespace

OrderedJson RankCandidates(const std::vector<TrialRecord>& records,
                           const std::vector<std::string>& criteria, const std::string& file) {
  core::ThrowUnless(!criteria.empty(), "rank: name at least one criterion (--criteria)");
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) ranked.push_back(&core::FindCriterion(name));
  int k = 0;
  const std::vector<Evaluation> evaluations = ReadEvaluations(records, file, &k);

  // The oracle: a trial with at least one successful candidate.
  std::int64_t oracle = 0, with_candidates = 0;
  for (const Evaluation& e : evaluations) {
    if (std::count(e.success.begin(), e.success.end(), -1) !=
        static_cast<std::ptrdiff_t>(e.success.size())) {
      ++with_candidates;
    }
    if (std::count(e.success.begin(), e.success.end(), 1) > 0) ++oracle;
  }
  const auto n_trials = static_cast<std::int64_t>(evaluations.size());

  OrderedJson out;
  out["k"] = k;
  out["trials"] = n_trials;
  out["trials_with_candidates"] = with_candidates;
  OrderedJson o = {{"successes", oracle}};
  o.update(Rate(oracle, n_trials));
  out["oracle"] = o;
  OrderedJson by_criterion = OrderedJson::object();
  for (size_t c = 0; c < ranked.size(); ++c) {
    CriterionTally tally(k);
    for (const Evaluation& e : evaluations) tally.Add(e, *ranked[c]);
    by_criterion[criteria[c]] = tally.ToJson();
  }
  out["criteria"] = by_criterion;
  return out;
}

OrderedJson RankRunFolder(const std::string& dir, const std::vector<std::string>& criteria) {
  const RunFolder folder(dir);
  const std::vector<TrialRecord> records = folder.ReadRecords(RunFolder::CutOff::kError);
  OrderedJson out = {{"dir", dir}};
  out.update(RankCandidates(records, criteria, folder.TrialsFile()));
  return out;
}

std::string FormatRankTable(const OrderedJson& ranking) {
  std::string text;
  char line[256];
  const auto pct = [](const OrderedJson& v) {
    return v.is_number() ? 100.0 * v.get<double>() : -1.0;
  };
  std::snprintf(line, sizeof line, "%lld trials, %lld with candidates, K = %d; oracle %.1f%%\n",
                static_cast<long long>(ranking.at("trials").get<std::int64_t>()),
                static_cast<long long>(ranking.at("trials_with_candidates").get<std::int64_t>()),
                ranking.at("k").get<int>(), pct(ranking.at("oracle").at("success_rate")));
  text += line;
  std::snprintf(line, sizeof line, "%-12s %8s %17s %8s %8s %8s\n", "criterion", "first", "wilson95",
                "unknown", "P@1", "rho");
  text += line;
  for (const auto& item : ranking.at("criteria").items()) {
    const OrderedJson& c = item.value();
    const OrderedJson& f = c.at("first_choice");
    const OrderedJson& w = f.at("wilson95");
    const OrderedJson& p = c.at("precision_at_k");
    const OrderedJson& rho = c.at("rank_correlation").at("spearman_mean");
    std::snprintf(line, sizeof line, "%-12s %7.1f%% [%5.1f%%, %5.1f%%] %8lld %7.1f%% %8.3f\n",
                  item.key().c_str(), pct(f.at("success_rate")),
                  w.is_array() ? 100.0 * w[0].get<double>() : -1.0,
                  w.is_array() ? 100.0 * w[1].get<double>() : -1.0,
                  static_cast<long long>(f.at("unknown").get<std::int64_t>()),
                  p.empty() ? -1.0 : pct(p[0].at("precision")),
                  rho.is_number() ? rho.get<double>() : std::nan(""));
    text += line;
  }
  return text;
}

}  // namespace binpick::eval
