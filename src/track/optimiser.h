// The objective (a batch of poses -> one Engine::Score call) and the two
// downhill-stepping optimisers of a stage (the paper's "multi-parameter" and
// "single variable with a final quadratic refinement").
//
// Units: poses in metres / degrees (body/model.h layout); steps likewise;
// scores are ScoreWeights-weighted sums over pixels of the chosen pyramid
// level (lower is better).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "body/model.h"
#include "engine/engine.h"

namespace ellitrack::track {

// How candidates are compared.
//
// With background images of the empty scene (FrameImages::has_background)
// and weights.background = true, the engine's background term makes the
// score (up to a per-frame constant) the whole-image difference of "model
// over background" against the target, so covering less cannot win.
//
// Without backgrounds the mask-only score rewards covering less (a limb
// hidden behind the torso removes its pixels from the sum). We then assume
// every uncovered pixel would differ from the target by `uncovered_cost`
// (the same weighted units as one pixel of Total()), i.e. subtract
// uncovered_cost * mask_pixels: this is the background term with a constant
// stand-in for |background - target|. A covered pixel then pays off when it
// matches better than uncovered_cost. 0 gives the paper's plain mask score.
// A quadratic pull towards a pose, added to every candidate's score (the
// refinement's smoothness term, RefineOptions::smoothness): at level 0,
// sum over DoF d of weight[d] * (pose[d] - centre[d])^2 in score units
// (centre in metres / degrees, weight in score units per m^2 / deg^2); at
// level l it is scaled by 4^-l, as the pixel count is, so it weighs the same
// against the images at every pyramid level.
struct PosePrior {
  std::vector<double> centre;  // size DofCount
  std::vector<double> weight;  // size DofCount, >= 0
  double Cost(const body::Pose& pose, int level = 0) const;
};

struct ScoreOptions {
  engine::ScoreWeights weights;  // weights.background needs images with backgrounds
  double uncovered_cost = 0.5;   // per mask pixel; used only when weights.background is false
  // Score batches incrementally against the search's current pose (engine
  // Batch::incremental: bit-identical scores, only the changed tiles ray-cast).
  bool incremental = true;
  std::optional<PosePrior> prior;  // none by default
};

// Scores batches of poses; counts what it scores. The optimisers see only
// this interface (tests drive them with analytic objectives).
class Objective {
 public:
  explicit Objective(const body::BodyModel& model) : model_(model) {}  // borrows the model
  virtual ~Objective() = default;

  // Scores every pose rendering the segments in the bitmask `segments`
  // (bit = segment id) at pyramid `level`: one score per pose, lower is
  // better. One call = one batch (EngineObjective: one Engine::Score call).
  // `reference`, when given, is a pose the candidates are close to (the
  // search's current pose): an objective may use it to score faster; the
  // scores must not depend on it.
  std::vector<double> Evaluate(std::span<const body::Pose> poses, std::uint64_t segments, int level,
                               const body::Pose* reference = nullptr);

  long evaluations() const { return evaluations_; }  // poses scored so far
  long calls() const { return calls_; }              // Evaluate calls (batches) so far
  const body::BodyModel& model() const { return model_; }

 protected:
  virtual std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t segments, int level,
                                         const body::Pose* reference) = 0;

 private:
  const body::BodyModel& model_;
  long evaluations_ = 0, calls_ = 0;
};

// The tracker's objective: body FK of every pose into one candidate-major
// ellipsoid batch, one Engine::Score call, scores summed over views
// (ScoreOptions above). Borrows the engine, which must have its scene and
// images set; with weights.background the images must have backgrounds (the
// engine interface cannot tell: TrackSequence checks it).
class EngineObjective final : public Objective {
 public:
  EngineObjective(engine::Engine& engine, const body::BodyModel& model, const ScoreOptions& options);

 protected:
  // With options.incremental and a reference, the reference is scored as
  // candidate 0 of an incremental batch (an extra candidate, not counted in
  // evaluations) and the others only where they differ from it.
  std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t segments, int level,
                                 const body::Pose* reference) override;

 private:
  engine::Engine& engine_;
  ScoreOptions options_;
};

// One stage's search space.
struct SearchProblem {
  std::vector<int> dofs;        // DoF optimised (indices)
  std::vector<double> steps;    // start step per entry of dofs (m or deg, > 0)
  std::uint64_t segments = 0;   // rendered segments
  int level = 0;                // pyramid level
  long max_evaluations = 20000; // budget; a batch is not split, so it may overrun by one batch
};

struct SearchResult {
  body::Pose pose;       // best pose found (within limits)
  double score = 0.0;    // its score
  long evaluations = 0;  // poses scored by this search
  long calls = 0;        // Objective::Evaluate calls (batches) by this search
};

struct PatternOptions {
  bool pairs = false;           // add the 4 diagonal moves of every DoF pair
  double min_step_scale = 0.25; // stop when the step falls below this x the start step
  double shrink = 0.5;          // step factor when no candidate improves
  // After a move, the move repeated from the new point and the sum of every
  // improving single move are scored at once (one small batch); the best of
  // them that improves is taken and its step repeated while it improves
  // (Hooke-Jeeves pattern moves), before the next pattern batch. A long
  // winning step then costs one-candidate batches instead of a pattern batch
  // per step (run-loop benchmark: 19 % fewer evaluations; off by default:
  // the forward passes scored no better, docs/track.md, sessions 23-24).
  bool pattern_moves = false;
  // Without pattern_moves: the next batch also holds the move repeated and
  // the sum of every improving single move (cheap help along correlated
  // valleys).
  bool accelerate = true;
};

struct SingleOptions {
  // After the DoF, also step along the isolated move of each DoF that has
  // one (moves.h), with the same probes and parabola.
  bool isolated = false;
  // Then also step along the aimed move of each DoF that has one (moves.h:
  // the segment moves, everything below it re-aimed at its distal points).
  bool aimed = false;
};

// Multi-parameter downhill stepping: every iteration scores the current
// pose and the pattern around it (+-step on each DoF, optionally the pairs)
// in one batch, moves to the best if it improves, else shrinks the step.
// Candidates are clamped into the limits (duplicates of the centre dropped).
// Stops when the step falls below min_step_scale x the start step or the
// budget is spent.
SearchResult PatternSearch(Objective& objective, const SearchProblem& problem, const body::Pose& start,
                           const PatternOptions& options);

// Single-variable stepping, one direction after another (each DoF, then
// with options.isolated each DoF's isolated move, then with options.aimed
// each DoF's aimed move): probes +-step and
// +-2 step in one batch, keeps stepping while the best is the outermost
// probe, then fits a parabola through the best probe and its two
// neighbours and scores its vertex (kept only when it is better). Skipped
// for non-convex or degenerate triples. Values are clamped into the limits
// (isolated and aimed moves that would leave them are not probed).
SearchResult SingleVariableSearch(Objective& objective, const SearchProblem& problem, const body::Pose& start,
                                  const SingleOptions& options = {});

// Vertex abscissa of the parabola through (x[i], f[i]), i = 0..2, with
// x0 < x1 < x2 and f1 <= min(f0, f2); nullopt when the triple is not
// strictly convex (or degenerate).
std::optional<double> ParabolaVertex(const std::array<double, 3>& x, const std::array<double, 3>& f);

}  // namespace ellitrack::track
