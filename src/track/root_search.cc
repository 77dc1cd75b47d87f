#include "track/root_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "track/moves.h"

namespace ellitrack::track {

RootSearchResult SearchRoot(Objective& objective, const body::BodyModel& model, const std::vector<bool>& free,
                            const body::Pose& pose, double score, std::uint64_t segments,
                            const RootSearchOptions& options) {
  if (options.population < 4)
    throw InvalidArgument("SearchRoot: population " + std::to_string(options.population) + " (needs >= 4)");
  RootSearchResult out{pose, score, 0};
  const AimedMoves aimed(model);
  std::vector<int> dofs;
  std::vector<double> unit;
  for (int d = 0; d < body::kRootDofCount; ++d)
    if (free[static_cast<std::size_t>(d)] && aimed.Applicable(d, free)) {
      dofs.push_back(d);
      unit.push_back(d < 3 ? options.unit_m : options.unit_deg);
    }
  const int n = static_cast<int>(dofs.size());
  if (n == 0 || options.generations <= 0) return out;
  // x (units) -> pose: the aimed moves in turn; nullopt outside the limits.
  auto pose_at = [&](const std::vector<double>& x) -> std::optional<body::Pose> {
    body::Pose p = pose;
    for (int i = 0; i < n; ++i) {
      std::optional<body::Pose> q = aimed.Move(p, dofs[static_cast<std::size_t>(i)], x[i] * unit[i]);
      if (!q) return std::nullopt;
      p = std::move(*q);
    }
    return p;
  };
  // Strategy parameters (the tutorial's defaults).
  const int lambda = options.population, mu = lambda / 2;
  std::vector<double> w(static_cast<std::size_t>(mu));
  for (int i = 0; i < mu; ++i) w[i] = std::log(mu + 0.5) - std::log(i + 1.0);
  const double wsum = std::accumulate(w.begin(), w.end(), 0.0);
  double w2 = 0.0;
  for (double& v : w) v /= wsum, w2 += v * v;
  const double mueff = 1.0 / w2, dn = n;
  const double cc = (4 + mueff / dn) / (dn + 4 + 2 * mueff / dn), cs = (mueff + 2) / (dn + mueff + 5);
  const double c1 = 2 / ((dn + 1.3) * (dn + 1.3) + mueff);
  const double cmu = std::min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((dn + 2) * (dn + 2) + mueff));
  const double damps = 1 + 2 * std::max(0.0, std::sqrt((mueff - 1) / (dn + 1)) - 1) + cs;
  const double chi_n = std::sqrt(dn) * (1 - 1 / (4 * dn) + 1 / (21 * dn * dn));
  // State: mean m, paths pc / ps, covariance C = B diag(D^2) B^T, step sigma.
  std::vector<double> m(static_cast<std::size_t>(n), 0.0), pc = m, ps = m;
  cv::Mat C = cv::Mat::eye(n, n, CV_64F), B = cv::Mat::eye(n, n, CV_64F);
  std::vector<double> D(static_cast<std::size_t>(n), 1.0);
  double sigma = options.sigma;
  std::mt19937 rng(20261215u);
  std::normal_distribution<double> normal;
  using Vec = std::vector<double>;
  for (int g = 0; g < options.generations; ++g) {
    std::vector<Vec> z(static_cast<std::size_t>(lambda), Vec(n)), y = z;
    std::vector<body::Pose> poses;
    for (int k = 0; k < lambda; ++k) {
      for (int attempt = 0;; ++attempt) {  // resample a candidate outside the limits (a few tries)
        for (int i = 0; i < n; ++i) z[k][i] = normal(rng);
        Vec x(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
          double v = 0.0;
          for (int j = 0; j < n; ++j) v += B.at<double>(i, j) * D[j] * z[k][j];
          y[k][i] = v;
          x[i] = m[i] + sigma * v;
        }
        if (std::optional<body::Pose> p = pose_at(x)) {
          poses.push_back(std::move(*p));
          break;
        }
        if (attempt == 20) return out;  // the mean sits at a limit: stop here
      }
    }
    const std::optional<body::Pose> centre = pose_at(m);
    const std::vector<double> scores = objective.Evaluate(poses, segments, 0, centre ? &*centre : &pose);
    out.evaluations += lambda;
    std::vector<int> order(static_cast<std::size_t>(lambda));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] < scores[b]; });
    if (scores[order[0]] < out.score) {
      out.score = scores[order[0]];
      out.pose = poses[static_cast<std::size_t>(order[0])];
    }
    // Recombination and adaptation.
    Vec yw(static_cast<std::size_t>(n), 0.0), zw = yw;
    for (int k = 0; k < mu; ++k)
      for (int i = 0; i < n; ++i) yw[i] += w[k] * y[order[k]][i], zw[i] += w[k] * z[order[k]][i];
    for (int i = 0; i < n; ++i) m[i] += sigma * yw[i];
    double ps_norm = 0.0;
    for (int i = 0; i < n; ++i) {
      double v = 0.0;  // B zw = C^(-1/2) yw
      for (int j = 0; j < n; ++j) v += B.at<double>(i, j) * zw[j];
      ps[i] = (1 - cs) * ps[i] + std::sqrt(cs * (2 - cs) * mueff) * v;
      ps_norm += ps[i] * ps[i];
    }
    ps_norm = std::sqrt(ps_norm);
    const bool hsig = ps_norm / std::sqrt(1 - std::pow(1 - cs, 2.0 * (g + 1))) / chi_n < 1.4 + 2 / (dn + 1);
    for (int i = 0; i < n; ++i) pc[i] = (1 - cc) * pc[i] + (hsig ? std::sqrt(cc * (2 - cc) * mueff) : 0.0) * yw[i];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double rank_mu = 0.0;
        for (int k = 0; k < mu; ++k) rank_mu += w[k] * y[order[k]][i] * y[order[k]][j];
        C.at<double>(i, j) = (1 - c1 - cmu) * C.at<double>(i, j) +
                             c1 * (pc[i] * pc[j] + (hsig ? 0.0 : cc * (2 - cc) * C.at<double>(i, j))) + cmu * rank_mu;
      }
    sigma *= std::exp((cs / damps) * (ps_norm / chi_n - 1));
    cv::Mat eigenvalues, eigenvectors;  // rows of eigenvectors: C's eigenvectors
    cv::eigen(C, eigenvalues, eigenvectors);
    for (int j = 0; j < n; ++j) {
      D[j] = std::sqrt(std::max(eigenvalues.at<double>(j), 1e-20));
      for (int i = 0; i < n; ++i) B.at<double>(i, j) = eigenvectors.at<double>(j, i);
    }
  }
  return out;
}

}  // namespace ellitrack::track
