#include "track/schedule.h"

#include <algorithm>
#include <set>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;

std::uint64_t Bits(const std::vector<const char*>& segments) {
  std::uint64_t m = 0;
  for (const char* s : segments) m |= std::uint64_t{1} << AdultModel().FindSegment(s);
  return m;
}

TEST_CASE("default schedule: root on the torso first, then outwards, every DoF once in the hierarchy") {
  const body::BodyModel& model = AdultModel();
  const Schedule s = DefaultSchedule(model);
  REQUIRE(s.stages.size() == 8);
  CHECK(s.stages[0].name == "root");
  CHECK(s.stages[0].dofs == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(s.stages[0].pairs);
  CHECK(s.RenderedSegments(0, 0) == Bits({"pelvis", "abdomen", "thorax"}));
  CHECK(s.RenderedSegments(0, 2) == Bits({"pelvis", "abdomen", "thorax", "l_clavicle", "r_clavicle", "l_upper_arm",
                                          "r_upper_arm", "l_forearm", "r_forearm"}));
  std::vector<std::string> names;
  for (const Stage& st : s.stages) names.push_back(st.name);
  CHECK(names == std::vector<std::string>{"root", "spine", "arms", "legs", "head", "hands", "feet", "body"});
  // Stages before the final whole-body one cover each of the 57 DoF exactly once.
  std::multiset<int> covered;
  for (std::size_t k = 0; k + 1 < s.stages.size(); ++k) covered.insert(s.stages[k].dofs.begin(), s.stages[k].dofs.end());
  CHECK(covered.size() == 57);
  CHECK(std::set<int>(covered.begin(), covered.end()).size() == 57);
  CHECK(s.stages.back().dofs.size() == 57);
  CHECK(s.RenderedSegments(0, s.stages.size() - 1) == (std::uint64_t{1} << 18) - 1);
  // Coarse to fine with shrinking steps, single-variable last.
  REQUIRE(s.rounds.size() == 3);
  CHECK(s.rounds[0].level == 2);
  CHECK(s.rounds[1].level == 1);
  CHECK(s.rounds[2].level == 0);
  CHECK(s.rounds[1].step_scale < s.rounds[0].step_scale);
  CHECK(s.rounds[2].step_scale < s.rounds[1].step_scale);
  CHECK(s.rounds[2].method == Method::kSingle);
  CHECK_FALSE(s.rounds[0].pattern_moves);
  CHECK_FALSE(s.rounds[1].pattern_moves);
  CHECK(std::all_of(s.free.begin(), s.free.end(), [](bool f) { return f; }));
}

TEST_CASE("schedule from TOML: stages, rounds, fixed DoF and joint/root shorthands") {
  const body::BodyModel& model = AdultModel();
  const Schedule s = ParseScheduleText(R"(
fixed = ["l_wrist", "root_y"]
max_evaluations = 500
branch_check = true
[[round]]
level = 1
step_scale = 0.5
method = "single"
whole_body = true
[[round]]
level = 0
min_step_scale = 0.125
shrink = 0.25
pattern_moves = true
stages = ["torso"]
[[stage]]
name = "torso"
dofs = ["root", "lumbar_flexion"]
segments = ["pelvis", "abdomen"]
step_m = 0.02
step_deg = 4
pairs = true
[[stage]]
dofs = ["l_wrist", "r_elbow"]
segments = ["r_forearm"]
isolated = true
aimed = true
scan = ["r_forearm", "l_hand"]
scan_rotation = true
scan_step_deg = 15
scan_range_deg = 45
)", model, "s.toml");
  CHECK(s.max_evaluations == 500);
  CHECK(s.branch_check);
  CHECK_FALSE(DefaultSchedule(model).branch_check);
  REQUIRE(s.rounds.size() == 2);
  CHECK(s.rounds[0].level == 1);
  CHECK(s.rounds[0].step_scale == 0.5);
  CHECK(s.rounds[0].method == Method::kSingle);
  CHECK(s.rounds[0].whole_body);
  CHECK(s.rounds[1].method == Method::kPattern);
  CHECK(s.rounds[1].min_step_scale == 0.125);
  CHECK(s.rounds[1].shrink == 0.25);
  CHECK(s.rounds[1].pattern_moves);
  CHECK_FALSE(s.rounds[0].pattern_moves);
  // No list: every stage runs; a list: only the stages it names.
  CHECK(s.rounds[0].stages.empty());
  CHECK(s.rounds[0].Runs("torso"));
  CHECK(s.rounds[0].Runs("stage1"));
  CHECK(s.rounds[1].stages == std::vector<std::string>{"torso"});
  CHECK(s.rounds[1].Runs("torso"));
  CHECK_FALSE(s.rounds[1].Runs("stage1"));
  REQUIRE(s.stages.size() == 2);
  CHECK(s.stages[0].name == "torso");
  // root_y is fixed, so it is left out.
  CHECK(s.stages[0].dofs == std::vector<int>{0, 2, 3, 4, 5, body::FindDof(model, "lumbar_flexion")});
  CHECK(s.stages[0].step_m == 0.02);
  CHECK(s.stages[0].step_deg == 4.0);
  CHECK(s.stages[0].pairs);
  CHECK(s.stages[1].name == "stage1");
  CHECK_FALSE(s.stages[0].isolated);
  CHECK(s.stages[0].scan.empty());
  CHECK(s.stages[1].isolated);
  CHECK_FALSE(s.stages[0].aimed);
  CHECK(s.stages[1].aimed);
  CHECK(s.stages[1].scan == std::vector<int>{model.FindSegment("r_forearm"), model.FindSegment("l_hand")});
  CHECK_FALSE(s.stages[0].scan_rotation);  // the default
  CHECK(s.stages[1].scan_rotation);
  CHECK(s.stages[1].scan_step_deg == 15.0);
  CHECK(s.stages[1].scan_range_deg == 45.0);
  const int elbow = body::FindDof(model, "r_elbow_flexion");
  CHECK(s.stages[1].dofs == std::vector<int>{elbow, elbow + 1, elbow + 2});  // l_wrist fixed
  CHECK_FALSE(s.free[static_cast<std::size_t>(body::FindDof(model, "l_wrist_rotation"))]);
  CHECK(s.free[static_cast<std::size_t>(body::FindDof(model, "r_wrist_rotation"))]);
  // whole_body in round 0: stage 0 renders everything scheduled.
  CHECK(s.RenderedSegments(0, 0) == Bits({"pelvis", "abdomen", "r_forearm"}));
  CHECK(s.RenderedSegments(1, 0) == Bits({"pelvis", "abdomen"}));
}

TEST_CASE("an empty table is the default schedule") {
  const body::BodyModel& model = AdultModel();
  const Schedule s = ParseScheduleText("", model, "s.toml");
  const Schedule d = DefaultSchedule(model);
  REQUIRE(s.stages.size() == d.stages.size());
  for (std::size_t k = 0; k < s.stages.size(); ++k) CHECK(s.stages[k].dofs == d.stages[k].dofs);
  CHECK(s.rounds.size() == d.rounds.size());
}

TEST_CASE("schedule errors name the file and the key") {
  const body::BodyModel& model = AdultModel();
  auto error = [&](const std::string& text) {
    try {
      ParseScheduleText(text, model, "s.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\", \"l_shoulda\"]\n"),
             Catch::Contains("s.toml") && Catch::Contains("stage[0].dofs[1]") && Catch::Contains("l_shoulda"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nsegments = [\"tail\"]\n"),
             Catch::Contains("stage[0].segments[0]") && Catch::Contains("tail"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nstep_deg = 0\n"), Catch::Contains("stage[0].step_deg: must be > 0"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nstep_m = -1\n"), Catch::Contains("stage[0].step_m: must be > 0"));
  CHECK_THAT(error("[[stage]]\nname = \"x\"\n"), Catch::Contains("stage[0].dofs: missing"));
  CHECK_THAT(error("min_body_px = -1\n"), Catch::Contains("min_body_px: must be >= 0"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nstepdeg = 2\n"), Catch::Contains("stage[0].stepdeg: unknown key"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nscan = [\"pelvis\"]\n"), Catch::Contains("stage[0].scan[0]"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nscan = [\"wing\"]\n"), Catch::Contains("wing"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nscan_step_deg = 0\n"), Catch::Contains("stage[0].scan_step_deg"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nscan_step_deg = 0.01\n"),
             Catch::Contains("stage[0].scan_step_deg: must be >= 0.5"));
  CHECK_THAT(error("[[stage]]\ndofs = [\"root\"]\nscan_range_deg = -5\n"), Catch::Contains("stage[0].scan_range_deg"));
  CHECK_THAT(error("[[round]]\nlevel = 3\n"), Catch::Contains("round[0].level: must be 0, 1 or 2"));
  CHECK_THAT(error("[[round]]\nmethod = \"simplex\"\n"), Catch::Contains("round[0].method"));
  CHECK_THAT(error("[[round]]\nshrink = 1.5\n"), Catch::Contains("round[0].shrink"));
  CHECK_THAT(error("[[round]]\npattern_moves = 1\n"), Catch::Contains("round[0].pattern_moves"));
  CHECK_THAT(error("[[round]]\nmin_step_scale = 0\n"), Catch::Contains("round[0].min_step_scale"));
  CHECK_THAT(error("[[round]]\nstages = [\"root\", \"lgs\"]\n"),
             Catch::Contains("round[0].stages[1]: unknown stage 'lgs'"));
  CHECK_THAT(error("[[round]]\nstages = []\n"), Catch::Contains("round[0].stages: must name at least one stage"));
  CHECK_THAT(error("[[stage]]\nname = \"a\"\ndofs = [\"root\"]\n[[stage]]\nname = \"a\"\ndofs = []\n"),
             Catch::Contains("stage[1].name: 'a' already names stage[0]"));
  CHECK_THAT(error("[[stage]]\nname = \"stage1\"\ndofs = [\"root\"]\n[[stage]]\ndofs = []\n"),
             Catch::Contains("stage[1].name: 'stage1' already names stage[0]"));  // the default name of stage 1
  // Checked against the schedule's own stages, which may follow the rounds.
  CHECK_THAT(error("[[round]]\nstages = [\"root\"]\n[[stage]]\nname = \"torso\"\ndofs = [\"root\"]\n"),
             Catch::Contains("round[0].stages[0]: unknown stage 'root'"));
  CHECK_THAT(error("fixed = [\"nose\"]\n"), Catch::Contains("fixed[0]") && Catch::Contains("nose"));
  CHECK_THAT(error("max_evaluations = 0\n"), Catch::Contains("max_evaluations"));
  CHECK_THAT(error("max_evaluations = 300.5\n"), Catch::Contains("s.toml: max_evaluations: must be a whole number >= 1"));
  CHECK_THAT(error("stages = 3\n"), Catch::Contains("stages: unknown key"));
  CHECK_THAT(error("round = 3\n"), Catch::Contains("round: expected a non-empty array of tables"));
  CHECK_THAT(error("[[stage]]\ndofs = \"root\"\n"), Catch::Contains("stage[0].dofs: expected an array of strings"));
  CHECK_THAT(error("max_evaluations = [\n"), Catch::Contains("s.toml:"));
}

TEST_CASE("FormatSchedule writes what ParseScheduleText reads back") {
  const body::BodyModel& model = AdultModel();
  Schedule s = ParseScheduleText("fixed = [\"l_wrist\", \"neck\"]\n", model, "s.toml");
  s.stages[0].name = "root \"quoted\"";
  s.rounds[1].whole_body = true;
  s.rounds[2].step_scale = 0.1;
  s.rounds[1].stages = {"legs", "root \"quoted\""};
  s.branch_check = true;        // not the defaults, so that the round trip shows
  s.min_body_px = 12.5;
  s.rounds[1].pattern_moves = true;
  s.stages[2].scan_rotation = true;
  s.stages[3].aimed = !s.stages[3].aimed;
  const std::string text = FormatSchedule(s, model);
  INFO(text);
  const Schedule back = ParseScheduleText(text, model, "formatted");
  CHECK(back.free == s.free);
  CHECK(back.max_evaluations == s.max_evaluations);
  CHECK(back.branch_check);
  CHECK(back.min_body_px == 12.5);
  REQUIRE(back.rounds.size() == s.rounds.size());
  for (std::size_t r = 0; r < s.rounds.size(); ++r) {
    CHECK(back.rounds[r].level == s.rounds[r].level);
    CHECK(back.rounds[r].step_scale == s.rounds[r].step_scale);
    CHECK(back.rounds[r].method == s.rounds[r].method);
    CHECK(back.rounds[r].min_step_scale == s.rounds[r].min_step_scale);
    CHECK(back.rounds[r].shrink == s.rounds[r].shrink);
    CHECK(back.rounds[r].pattern_moves == s.rounds[r].pattern_moves);
    CHECK(back.rounds[r].whole_body == s.rounds[r].whole_body);
    CHECK(back.rounds[r].stages == s.rounds[r].stages);
  }
  REQUIRE(back.stages.size() == s.stages.size());
  CHECK(s.stages[4].dofs.empty());  // head: neck fixed, but it still adds the head to the render
  for (std::size_t k = 0; k < s.stages.size(); ++k) {
    CHECK(back.stages[k].name == s.stages[k].name);
    CHECK(back.stages[k].dofs == s.stages[k].dofs);
    CHECK(back.stages[k].segments == s.stages[k].segments);
    CHECK(back.stages[k].step_m == s.stages[k].step_m);
    CHECK(back.stages[k].step_deg == s.stages[k].step_deg);
    CHECK(back.stages[k].pairs == s.stages[k].pairs);
    CHECK(back.stages[k].isolated == s.stages[k].isolated);
    CHECK(back.stages[k].aimed == s.stages[k].aimed);
    CHECK(back.stages[k].scan == s.stages[k].scan);
    CHECK(back.stages[k].scan_rotation == s.stages[k].scan_rotation);
    CHECK(back.stages[k].scan_step_deg == s.stages[k].scan_step_deg);
    CHECK(back.stages[k].scan_range_deg == s.stages[k].scan_range_deg);
  }
}

TEST_CASE("schedule errors carry the table's prefix") {
  const toml::table t = toml::parse("[[stage]]\ndofs = [\"bogus\"]\n");
  CHECK_THROWS_WITH(ParseSchedule(t, AdultModel(), "session.toml", "track"),
                    Catch::Contains("session.toml: track.stage[0].dofs[0]"));
}

TEST_CASE("ResolveDofs: DoF names, joint names, root, empty when unknown") {
  const body::BodyModel& model = AdultModel();
  CHECK(ResolveDofs(model, "root").size() == 6);
  CHECK(ResolveDofs(model, "l_knee").size() == 3);
  CHECK(ResolveDofs(model, "l_knee_flexion") == std::vector<int>{body::FindDof(model, "l_knee_flexion")});
  CHECK(ResolveDofs(model, "knee").empty());
}

}  // namespace
}  // namespace ellitrack::track
