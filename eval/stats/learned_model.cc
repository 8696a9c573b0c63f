#include "eval/stats/learned_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/io/output_file.h"
#include "eval/stats/candidate_evaluation.h"
#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

using OrderedJson = nlohmann::ordered_json;

double Sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

std::vector<double> ReadNumbers(const nlohmann::json& j, const char* key, const std::string& file) {
  const auto it = j.find(key);
  core::ThrowUnless(it != j.end() && it->is_array(),
                    file + ": " + key + ": expected an array of numbers, got " +
                        (it == j.end() ? std::string("nothing") : it->dump()));
  std::vector<double> v;
  for (size_t i = 0; i < it->size(); ++i) {
    core::ThrowUnless((*it)[i].is_number(), file + ": " + key + "[" + std::to_string(i) +
                                                "]: not a number: " + (*it)[i].dump());
    v.push_back((*it)[i].get<double>());
  }
  return v;
}

}  // namespace

std::vector<CandidateSample> CollectCandidateSamples(const std::vector<std::string>& dirs) {
  std::vector<CandidateSample> samples;
  for (const std::string& dir : dirs) {
    const std::string path = dir + "/trials.jsonl";
    const std::vector<TrialRecord> records = ParseTrialRecords(ReadFileOrThrow(path), path);
    bool any = false;
    for (const TrialRecord& r : records) {
      const auto it = r.details.find("evaluate_all");
      if (it == r.details.end() || !it->contains("grasps")) continue;
      any = true;
      const Evaluation e = ReadEvaluation(r, path);
      const core::RankingContext context(e.silhouette, e.grasper);
      for (size_t g = 0; g < e.grasps.size(); ++g) {
        if (e.success[g] < 0 || !e.admissible[g]) continue;
        samples.push_back({core::GraspFeatures(e.grasps[g], context), e.success[g],
                           dir + "#" + std::to_string(e.index)});
      }
    }
    core::ThrowUnless(any, path + ": no candidate evaluation (details.evaluate_all.grasps): "
                              "fit-criterion needs runs made with binpick trials --evaluate-all K");
  }
  return samples;
}

core::LogisticModel FitLogisticModel(const std::vector<CandidateSample>& samples, double l2) {
  const auto& names = core::GraspFeatureNames();
  const auto d = static_cast<Eigen::Index>(names.size());
  const auto n = static_cast<Eigen::Index>(samples.size());
  const auto positives = std::count_if(samples.begin(), samples.end(),
                                       [](const CandidateSample& s) { return s.success == 1; });
  core::ThrowUnless(positives > 0 && positives < n,
                    "fit-criterion: need candidates of both outcomes, got " + std::to_string(n) +
                        " with " + std::to_string(positives) + " successes");
  core::LogisticModel m;
  m.features = names;
  m.mean.assign(names.size(), 0.0);
  m.scale.assign(names.size(), 1.0);
  for (Eigen::Index j = 0; j < d; ++j) {
    const auto jj = static_cast<size_t>(j);
    double sum = 0.0, sq = 0.0;
    for (const auto& s : samples) sum += s.features[jj];
    m.mean[jj] = sum / static_cast<double>(n);
    for (const auto& s : samples) sq += std::pow(s.features[jj] - m.mean[jj], 2);
    const double sd = std::sqrt(sq / static_cast<double>(n));
    m.scale[jj] = sd > 1e-12 ? sd : 1.0;  // a constant feature stays unscaled (weight -> 0)
  }
  // Design matrix with the bias as column d.
  Eigen::MatrixXd x(n, d + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const CandidateSample& s = samples[static_cast<size_t>(i)];
    for (Eigen::Index j = 0; j < d; ++j) {
      const auto jj = static_cast<size_t>(j);
      x(i, j) = (s.features[jj] - m.mean[jj]) / m.scale[jj];
    }
    x(i, d) = 1.0;
    y(i) = s.success;
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(d + 1);
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(d + 1, l2);
  penalty(d) = 1e-9;  // the bias is not shrunk; the tiny term keeps the Hessian definite
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::VectorXd p = (x * beta).unaryExpr([](double z) { return Sigmoid(z); });
    const Eigen::VectorXd w = p.array() * (1.0 - p.array());
    const Eigen::VectorXd gradient = x.transpose() * (p - y) + penalty.cwiseProduct(beta);
    Eigen::MatrixXd hessian = x.transpose() * w.asDiagonal() * x;
    hessian.diagonal() += penalty;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta -= step;
    if (step.norm() < 1e-10) break;
  }
  m.weights.assign(names.size(), 0.0);
  for (Eigen::Index j = 0; j < d; ++j) m.weights[static_cast<size_t>(j)] = beta(j);
  m.bias = beta(d);
  return m;
}

OrderedJson CrossValidateByPile(const std::vector<CandidateSample>& samples, int folds,
                                double l2) {
  core::ThrowUnless(folds >= 2, "fit-criterion: --folds must be >= 2, got " + std::to_string(folds));
  std::map<std::string, int> fold_of;
  for (const auto& s : samples) fold_of[s.pile] = 0;
  int position = 0;
  for (auto& [pile, fold] : fold_of) fold = position++ % folds;
  double log_loss = 0.0;
  std::int64_t correct = 0, tested = 0, first_piles = 0, first_successes = 0, positives = 0;
  for (int f = 0; f < folds; ++f) {
    std::vector<CandidateSample> train;
    for (const auto& s : samples) {
      if (fold_of[s.pile] != f) train.push_back(s);
    }
    const core::LogisticModel model = FitLogisticModel(train, l2);
    std::map<std::string, std::pair<double, int>> best;  // pile -> (logit, success)
    for (const auto& s : samples) {
      if (fold_of[s.pile] != f) continue;
      const double z = core::LogisticLogit(model, s.features);
      const double p = std::clamp(Sigmoid(z), 1e-12, 1.0 - 1e-12);
      log_loss -= s.success == 1 ? std::log(p) : std::log(1.0 - p);
      correct += (p >= 0.5) == (s.success == 1) ? 1 : 0;
      positives += s.success;
      ++tested;
      const auto it = best.find(s.pile);
      if (it == best.end() || z > it->second.first) best[s.pile] = {z, s.success};
    }
    for (const auto& [pile, b] : best) {
      ++first_piles;
      first_successes += b.second;
    }
  }
  const Interval w = first_piles > 0 ? WilsonInterval(first_successes, first_piles) : Interval{};
  const auto ratio = [](std::int64_t a, std::int64_t b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  return OrderedJson{
      {"folds", folds},
      {"piles", static_cast<std::int64_t>(fold_of.size())},
      {"samples", tested},
      {"log_loss", tested > 0 ? log_loss / static_cast<double>(tested) : 0.0},
      {"accuracy", ratio(correct, tested)},
      {"base_rate", ratio(positives, tested)},
      {"first_choice",
       {{"piles", first_piles},
        {"successes", first_successes},
        {"success_rate", ratio(first_successes, first_piles)},
        {"wilson95", {w.lo, w.hi}}}}};
}

OrderedJson LogisticModelToJson(const core::LogisticModel& m) {
  return OrderedJson{{"model", "logistic"}, {"features", m.features}, {"mean", m.mean},
                     {"scale", m.scale},    {"weights", m.weights},   {"bias", m.bias}};
}

core::LogisticModel ReadLogisticModel(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFileOrThrow(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(path + ": not JSON: " + e.what());
  }
  core::ThrowUnless(j.is_object(), path + ": expected a model object");
  const auto kind = j.find("model");
  core::ThrowUnless(kind != j.end() && *kind == "logistic",
                    path + ": model: expected \"logistic\", got " +
                        (kind == j.end() ? std::string("nothing") : kind->dump()));
  core::LogisticModel m;
  const auto features = j.find("features");
  core::ThrowUnless(features != j.end() && features->is_array(),
                    path + ": features: expected an array of names");
  for (const auto& f : *features) {
    core::ThrowUnless(f.is_string(), path + ": features: not a name: " + f.dump());
    m.features.push_back(f.get<std::string>());
  }
  m.mean = ReadNumbers(j, "mean", path);
  m.scale = ReadNumbers(j, "scale", path);
  m.weights = ReadNumbers(j, "weights", path);
  const auto bias = j.find("bias");
  core::ThrowUnless(bias != j.end() && bias->is_number(),
                    path + ": bias: expected a number, got " +
                        (bias == j.end() ? std::string("nothing") : bias->dump()));
  m.bias = bias->get<double>();
  core::ValidateLogisticModel(m, path);
  return m;
}

void RegisterLearnedCriterion() {
  static std::once_flag once;
  std::call_once(once, [] {
    core::RegisterCriterionFactory(
        "learned",
        "learned:MODEL.json: logistic regression on grasp features fitted to executed "
        "candidates (binpick fit-criterion)",
        [](const std::string& path) {
          return core::LearnedCriterion(ReadLogisticModel(path), "logistic model " + path);
        });
  });
}

}  // namespace binpick::eval
