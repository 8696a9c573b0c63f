#include "eval/stats/learned_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/io/output_file.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

size_t FeatureCount() { return core::GraspFeatureNames().size(); }

// A sample whose first feature is `x` and every other feature a constant.
CandidateSample Sample(double x, int success, const std::string& pile) {
  CandidateSample s;
  s.features.assign(FeatureCount(), 2.5);
  s.features[0] = x;
  s.success = success;
  s.pile = pile;
  return s;
}

fs::path ScratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("binpick_learned_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Hand computation: x = -1 succeeds 1 time in 4, x = +1 3 times in 4. Standardised x is x
// itself (mean 0, sd 1), so the unpenalised maximum likelihood has p(+1) = 3/4 and
// p(-1) = 1/4: weight ln 3, bias 0. The constant features get weight 0.
TEST(LearnedModel, FitMatchesTheMaximumLikelihoodOfATwoLevelFeature) {
  std::vector<CandidateSample> samples;
  for (int i = 0; i < 4; ++i) samples.push_back(Sample(-1.0, i == 0 ? 1 : 0, "p"));
  for (int i = 0; i < 4; ++i) samples.push_back(Sample(+1.0, i == 0 ? 0 : 1, "p"));
  const core::LogisticModel m = FitLogisticModel(samples, 0.0);
  EXPECT_NEAR(m.mean[0], 0.0, 1e-12);
  EXPECT_NEAR(m.scale[0], 1.0, 1e-12);
  EXPECT_NEAR(m.weights[0], std::log(3.0), 1e-6);
  EXPECT_NEAR(m.bias, 0.0, 1e-6);
  for (size_t j = 1; j < FeatureCount(); ++j) EXPECT_NEAR(m.weights[j], 0.0, 1e-9) << j;
  EXPECT_GT(core::LogisticLogit(m, Sample(1.0, 0, "").features),
            core::LogisticLogit(m, Sample(-1.0, 0, "").features));
}

// A strong penalty shrinks the weight towards 0 and leaves the bias at the base rate's
// logit (6 successes of 8: ln 3).
TEST(LearnedModel, PenaltyShrinksWeightsButNotTheBias) {
  std::vector<CandidateSample> samples;
  for (int i = 0; i < 4; ++i) samples.push_back(Sample(-1.0, i < 2 ? 1 : 0, "p"));
  for (int i = 0; i < 4; ++i) samples.push_back(Sample(+1.0, 1, "p"));
  const core::LogisticModel free = FitLogisticModel(samples, 0.0);
  const core::LogisticModel shrunk = FitLogisticModel(samples, 1e6);
  EXPECT_GT(free.weights[0], 1.0);
  EXPECT_LT(std::abs(shrunk.weights[0]), 1e-4);
  EXPECT_NEAR(shrunk.bias, std::log(3.0), 1e-3);
}

TEST(LearnedModel, OneOutcomeOnlyIsRefused) {
  const std::vector<CandidateSample> samples = {Sample(0.0, 1, "a"), Sample(1.0, 1, "b")};
  EXPECT_THROW(FitLogisticModel(samples, 1.0), core::InputError);
}

// Twelve piles, each one success (x = +1) and one failure (x = -1): held-out piles are
// ranked by a model that never saw them, and its first choice is right on every pile.
TEST(LearnedModel, CrossValidationHoldsOutWholePiles) {
  std::vector<CandidateSample> samples;
  for (int p = 0; p < 12; ++p) {
    const std::string pile = "run#" + std::to_string(p);
    samples.push_back(Sample(-1.0 + 0.01 * p, 0, pile));
    samples.push_back(Sample(1.0 + 0.01 * p, 1, pile));
  }
  const nlohmann::ordered_json cv = CrossValidateByPile(samples, 4, 1.0);
  EXPECT_EQ(cv["folds"], 4);
  EXPECT_EQ(cv["piles"], 12);
  EXPECT_EQ(cv["samples"], 24);
  EXPECT_EQ(cv["first_choice"]["piles"], 12);
  EXPECT_EQ(cv["first_choice"]["successes"], 12);
  EXPECT_DOUBLE_EQ(cv["accuracy"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(cv["base_rate"].get<double>(), 0.5);
  EXPECT_THROW(CrossValidateByPile(samples, 1, 1.0), core::InputError);
}

// One pile contradicts the seven others (its success has the low x). Held out, every pile
// is ranked by the model of the others, so the odd pile's first choice is its failure and
// the seven others' are their successes: the first-choice count is by outcome, per pile.
TEST(LearnedModel, CrossValidationScoresEachHeldOutPileOnce) {
  std::vector<CandidateSample> samples;
  for (int p = 0; p < 8; ++p) {
    const std::string pile = "run#" + std::to_string(p);
    const bool odd_one = p == 3;
    const CandidateSample lo = Sample(-1.0, odd_one ? 1 : 0, pile);
    const CandidateSample hi = Sample(1.0, odd_one ? 0 : 1, pile);
    samples.push_back(lo);
    samples.push_back(hi);
  }
  const nlohmann::ordered_json cv = CrossValidateByPile(samples, 8, 1e-3);
  EXPECT_EQ(cv["first_choice"]["piles"], 8);
  EXPECT_EQ(cv["first_choice"]["successes"], 7);
}

TEST(LearnedModel, ModelFileRoundTripsAndRanksAsTheFit) {
  std::vector<CandidateSample> samples;
  for (int i = 0; i < 6; ++i) samples.push_back(Sample(0.1 * i, i >= 3 ? 1 : 0, "p"));
  const core::LogisticModel m = FitLogisticModel(samples, 1.0);
  const fs::path dir = ScratchDir("roundtrip");
  const std::string path = (dir / "model.json").string();
  WriteFileAtomically(path, LogisticModelToJson(m).dump(2) + "\n");
  const core::LogisticModel back = ReadLogisticModel(path);
  EXPECT_EQ(back.features, m.features);
  EXPECT_EQ(back.weights, m.weights);
  EXPECT_EQ(back.bias, m.bias);
  const auto& f = samples[4].features;
  EXPECT_EQ(core::LogisticLogit(back, f), core::LogisticLogit(m, f));
}

std::string ReadError(const std::string& path) {
  try {
    ReadLogisticModel(path);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LearnedModel, BadModelFilesNameTheFileAndField) {
  const fs::path dir = ScratchDir("bad");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string not_json = write("a.json", "{");
  EXPECT_NE(ReadError(not_json).find(not_json + ": not JSON"), std::string::npos);
  const std::string kind = write("b.json", R"({"model": "tree"})");
  EXPECT_NE(ReadError(kind).find("model: expected \"logistic\", got \"tree\""),
            std::string::npos);
  const std::string weights = write(
      "c.json", R"({"model": "logistic", "features": [], "mean": [], "scale": [],
                    "weights": [1, "x"], "bias": 0})");
  EXPECT_NE(ReadError(weights).find("weights[1]: not a number: \"x\""), std::string::npos);
  const std::string sizes = write(
      "d.json", R"({"model": "logistic", "features": ["a"], "mean": [0], "scale": [1],
                    "weights": [1], "bias": 0})");
  EXPECT_NE(ReadError(sizes).find(sizes), std::string::npos);
}

}  // namespace
}  // namespace binpick::eval
