#include "eval/run/evaluate_all.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/planner/ranking.h"
#include "eval/stats/candidate_evaluation.h"
#include "eval/stats/offline_ranking.h"

namespace binpick::eval {
namespace {

core::Silhouette Square(double side) {
  core::Silhouette s;
  core::Contour c;
  c.closed = true;
  c.points = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  s.contours.push_back(c);
  return s;
}

// An evaluation of `n` grasps whose tolerance score rises with the index (wider theta
// ranges), with the given candidates.
sim::CandidateEvaluation Evaluation(int n, const std::vector<sim::CandidateOutcome>& candidates) {
  sim::CandidateEvaluation e;
  e.part = 0;
  e.silhouette = Square(0.05);
  for (int g = 0; g < n; ++g) {
    core::Grasp grasp;
    grasp.theta = 0.1 * g;
    grasp.theta_range = {0.0, 0.01 * (g + 1)};
    grasp.delta_range = {-0.001, 0.001};
    grasp.center = {0.025, 0.025};
    grasp.aperture = 0.05;
    grasp.contacts[0] = {{0.0, 0.01}, {0.0, 0.04}};
    grasp.contacts[1] = {{0.05, 0.01}, {0.05, 0.04}};
    e.grasps.push_back(grasp);
    e.feasible.push_back(true);
  }
  const core::RankingContext context(e.silhouette, core::Grasper{});
  std::vector<double> scores;
  for (const core::Grasp& g : e.grasps) {
    scores.push_back(core::FindCriterion("tolerance").score(g, context));
  }
  e.scores.push_back(scores);
  e.candidates = candidates;
  e.common.points = 100;
  return e;
}

sim::CandidateOutcome Candidate(int grasp, bool admissible, sim::PickOutcome outcome) {
  sim::CandidateOutcome c;
  c.grasp = grasp;
  c.admissible = admissible;
  c.result.outcome = outcome;
  c.result.points = 110;  // 10 landing checks
  return c;
}

TEST(EvaluateAllTest, GraspJsonRoundTripsExactly) {
  core::Grasp g;
  g.type = core::GraspType::kButterfly;
  g.primitives = {3, 7};
  g.theta = 0.1234567890123456;
  g.theta_range = {0.1, 0.2};
  g.delta = -0.00123;
  g.delta_range = {-0.002, 1.0 / 3.0};
  g.center = {0.1, -0.2};
  g.aperture = 0.0456;
  g.contacts[0] = {{1, 2}, {3, 4}};
  g.contacts[1] = {{5, 6}, {7, 8}};
  const nlohmann::json j = nlohmann::json::parse(EvaluatedGraspToJson(g, false).dump());
  bool feasible = true;
  const core::Grasp back = EvaluatedGraspFromJson(j, "t", &feasible);
  EXPECT_FALSE(feasible);
  EXPECT_EQ(back.type, g.type);
  EXPECT_EQ(back.primitives, g.primitives);
  EXPECT_EQ(back.theta, g.theta);
  EXPECT_EQ(back.delta_range.hi, g.delta_range.hi);
  EXPECT_EQ(back.contacts[1].b, g.contacts[1].b);
  nlohmann::json bad = j;
  bad["type"] = "pinch";
  EXPECT_THROW(EvaluatedGraspFromJson(bad, "t", &feasible), core::InputError);
  bad = j;
  bad.erase("center");
  EXPECT_THROW(EvaluatedGraspFromJson(bad, "t", &feasible), core::InputError);
}

TEST(EvaluateAllTest, FirstChoiceSkipsOccupiedLandingZonesAndCountsTheirChecks) {
  // tolerance ranks 3 > 2 > 1 > 0; grasp 3's landing zones are occupied.
  const sim::CandidateEvaluation e =
      Evaluation(4, {Candidate(2, true, sim::PickOutcome::kSuccess),
                     Candidate(3, false, sim::PickOutcome::kNoGrasp)});
  const std::vector<TrialRecord> records = EvaluationToRecords(e, {"tolerance"}, {}, 2);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].outcome, "success");
  EXPECT_EQ(records[0].details["evaluate_all"]["first_choice"], 2);
  EXPECT_EQ(records[0].details["evaluate_all"]["passed_over"], 1);
  EXPECT_EQ(records[0].points, 120);  // the shared 100, its own 10 and grasp 3's 10
  EXPECT_EQ(records[0].details["evaluate_all"]["grasps"].size(), 4u);

  // K = 1: its only candidate is occupied, a known no_grasp.
  const sim::CandidateEvaluation one =
      Evaluation(4, {Candidate(3, false, sim::PickOutcome::kNoGrasp)});
  EXPECT_EQ(EvaluationToRecords(one, {"tolerance"}, {}, 1)[0].outcome, "no_grasp");
}

TEST(EvaluateAllTest, OfflineRankingScoresAnyCriterionAndFlagsUnknownChoices) {
  // Trial 0: tolerance's 2 best (3, 2) were executed: 3 failed, 2 succeeded.
  // Trial 1: only grasp 0 was executed (it succeeded).
  std::vector<TrialRecord> records;
  sim::CandidateEvaluation t0 = Evaluation(4, {Candidate(2, true, sim::PickOutcome::kSuccess),
                                               Candidate(3, true, sim::PickOutcome::kMissed)});
  sim::CandidateEvaluation t1 = Evaluation(4, {Candidate(0, true, sim::PickOutcome::kSuccess)});
  for (const auto* e : {&t0, &t1}) {
    TrialRecord r = EvaluationToRecords(*e, {"tolerance"}, {}, 2)[0];
    r.index = static_cast<std::int64_t>(records.size());
    records.push_back(r);
  }
  const nlohmann::ordered_json rank = RankCandidates(records, {"tolerance"}, "t.jsonl");
  const auto& tol = rank["criteria"]["tolerance"];
  // Trial 0: first choice grasp 3 failed; trial 1: its best grasp (3) was never executed.
  EXPECT_EQ(tol["first_choice"]["evaluated"], 1);
  EXPECT_EQ(tol["first_choice"]["unknown"], 1);
  EXPECT_EQ(tol["first_choice"]["successes"], 0);
  // Precision at 1 over trial 0 only (0/1); at 2, (0 + 1) / 2.
  EXPECT_EQ(tol["precision_at_k"][0]["trials"], 1);
  EXPECT_DOUBLE_EQ(tol["precision_at_k"][0]["precision"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(tol["precision_at_k"][1]["precision"].get<double>(), 0.5);
  // Trial 0's two candidates: higher score failed: rho = -1.
  EXPECT_EQ(tol["rank_correlation"]["trials"], 1);
  EXPECT_DOUBLE_EQ(tol["rank_correlation"]["spearman_mean"].get<double>(), -1.0);
  EXPECT_EQ(rank["oracle"]["successes"], 2);
  // A plain run's records carry no evaluation: a clear error.
  std::vector<TrialRecord> plain(1);
  EXPECT_THROW(RankCandidates(plain, {"tolerance"}, "t.jsonl"), core::InputError);
  EXPECT_THROW(RankCandidates(records, {"nonsense"}, "t.jsonl"), core::InputError);
}

TEST(EvaluateAllTest, OfflineEvaluationKeepsTheSeedAndIndexOfItsTrial) {
  // `binpick rank` seeds robust_epsilon with RankingSeed(run seed, trial index), as the
  // trial did online: the evaluation must carry both.
  TrialRecord r = EvaluationToRecords(Evaluation(2, {}), {"tolerance"}, {}, 1)[0];
  r.seed = 7;
  r.index = 3;
  const eval::Evaluation e = ReadEvaluation(r, "t.jsonl");
  EXPECT_EQ(e.seed, 7u);
  EXPECT_EQ(e.index, 3);
}

}  // namespace
}  // namespace binpick::eval
