// Transitions through the confident region of a latent space (a cheapest route on a graph over
// the training latent means, played at the data's speed) and CRBM continuation from a frame.
#include "core/authoring/transitions.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/authoring/latent_path.h"

namespace motionlab {

namespace {

struct Edge {
  int to = 0;
  double cost = 0.0;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                   values.end());
  return values[middle];
}

}  // namespace

LatentTransition latentTransition(const LatentDecoder& decoder,
                                  const std::vector<RowRange>& sequences, int fromRow, int toRow,
                                  const TransitionOptions& options) {
  const Eigen::MatrixXd& X = decoder.trainingLatents();
  const int n = static_cast<int>(X.rows());
  if (fromRow < 0 || fromRow >= n || toRow < 0 || toRow >= n)
    throw std::invalid_argument("transition: rows " + std::to_string(fromRow) + " and " +
                                std::to_string(toRow) + " must lie in 0.." + std::to_string(n - 1));
  if (options.neighbours < 1 || options.neighbours >= std::max(n, 2) ||
      !(options.varianceWeight >= 0.0) || !(options.speedScale > 0.0) || options.maxFrames < 2)
    throw std::invalid_argument(
        "transition: neighbours must lie in 1..rows-1, varianceWeight >= 0, speedScale > 0, "
        "maxFrames >= 2");

  // Candidate edges: k nearest neighbours and the next row of each sequence.
  std::vector<std::pair<int, int>> pairs;
  const Eigen::VectorXd norms = X.rowwise().squaredNorm();
  std::vector<std::pair<double, int>> distances(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd d2 = (norms.array() + norms(i)).matrix() - 2.0 * X * X.row(i).transpose();
    for (int j = 0; j < n; ++j) distances[static_cast<size_t>(j)] = {j == i ? 1e300 : d2(j), j};
    const int k = std::min(options.neighbours, n - 1);
    std::partial_sort(distances.begin(), distances.begin() + k, distances.end());
    for (int m = 0; m < k; ++m) pairs.emplace_back(i, distances[static_cast<size_t>(m)].second);
  }
  for (const RowRange& range : sequences)
    for (int r = range.start; r + 1 < range.end; ++r) pairs.emplace_back(r, r + 1);
  // And the Euclidean minimum spanning tree (Prim, O(N^2)), so that the graph is connected
  // even where the neighbours form separate clusters (one per sequence, say).
  {
    std::vector<double> reach(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
    std::vector<int> from(static_cast<size_t>(n), -1);
    std::vector<bool> inTree(static_cast<size_t>(n), false);
    int current = 0;
    for (int added = 1; added < n; ++added) {
      inTree[static_cast<size_t>(current)] = true;
      const Eigen::VectorXd d2 =
          (norms.array() + norms(current)).matrix() - 2.0 * X * X.row(current).transpose();
      int next = -1;
      for (int j = 0; j < n; ++j) {
        const size_t k = static_cast<size_t>(j);
        if (inTree[k]) continue;
        if (d2(j) < reach[k]) {
          reach[k] = d2(j);
          from[k] = current;
        }
        if (next < 0 || reach[k] < reach[static_cast<size_t>(next)]) next = j;
      }
      pairs.emplace_back(from[static_cast<size_t>(next)], next);
      current = next;
    }
  }

  // Their costs: length x (mean variance at both ends and the midpoint / median variance)^w.
  Eigen::MatrixXd midpoints(static_cast<Eigen::Index>(pairs.size()), X.cols());
  for (size_t e = 0; e < pairs.size(); ++e)
    midpoints.row(static_cast<Eigen::Index>(e)) =
        0.5 * (X.row(pairs[e].first) + X.row(pairs[e].second));
  const Eigen::VectorXd midVariance = decoder.variance(midpoints);
  const Eigen::VectorXd& pointVariance = decoder.trainingVariances();
  const double reference =
      std::max(median(std::vector<double>(pointVariance.data(), pointVariance.data() + n)), 1e-300);
  std::vector<std::vector<Edge>> graph(static_cast<size_t>(n));
  for (size_t e = 0; e < pairs.size(); ++e) {
    const auto [a, b] = pairs[e];
    const double length = (X.row(a) - X.row(b)).norm();
    const double variance =
        (pointVariance(a) + pointVariance(b) + midVariance(static_cast<Eigen::Index>(e))) / 3.0;
    const double cost = length * std::pow(variance / reference, options.varianceWeight);
    graph[static_cast<size_t>(a)].push_back({b, cost});
    graph[static_cast<size_t>(b)].push_back({a, cost});
  }

  // Dijkstra from fromRow.
  std::vector<double> best(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> previous(static_cast<size_t>(n), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  best[static_cast<size_t>(fromRow)] = 0.0;
  queue.push({0.0, fromRow});
  while (!queue.empty()) {
    const auto [cost, node] = queue.top();
    queue.pop();
    if (cost > best[static_cast<size_t>(node)]) continue;
    if (node == toRow) break;
    for (const Edge& edge : graph[static_cast<size_t>(node)]) {
      const double next = cost + edge.cost;
      if (next < best[static_cast<size_t>(edge.to)]) {
        best[static_cast<size_t>(edge.to)] = next;
        previous[static_cast<size_t>(edge.to)] = node;
        queue.push({next, edge.to});
      }
    }
  }
  if (!std::isfinite(best[static_cast<size_t>(toRow)]))
    throw std::logic_error("transition: the graph is not connected");
  LatentTransition result;
  result.cost = best[static_cast<size_t>(toRow)];
  for (int node = toRow; node != -1; node = previous[static_cast<size_t>(node)])
    result.route.push_back(node);
  std::reverse(result.route.begin(), result.route.end());

  // The data's median latent step per frame sets the pace.
  std::vector<double> steps;
  for (const RowRange& range : sequences)
    for (int r = range.start; r + 1 < range.end; ++r)
      steps.push_back((X.row(r + 1) - X.row(r)).norm());
  const double speed = std::max(median(steps), 1e-12) * options.speedScale;
  std::vector<LatentControlPoint> controls;
  double travelled = 0.0;
  for (size_t k = 0; k < result.route.size(); ++k) {
    const Eigen::RowVectorXd point = X.row(result.route[k]);
    if (k > 0) {
      const double step = (point - controls.back().point).norm();
      if (step < 1e-12) continue;  // a repeated point adds no time
      travelled += step;
    }
    controls.push_back({travelled / speed, point});
  }
  result.length = travelled;
  if (controls.size() == 1) controls.push_back({1.0, controls.front().point});
  const LatentPath path(controls, PathInterpolation::CatmullRom);
  // One frame per unit of time (the times are in frames); the last frame lands on toRow.
  const double frames = std::max(2.0, std::ceil(path.endTime()) + 1.0);
  if (frames > options.maxFrames)
    throw std::invalid_argument("transition: the route needs " + std::to_string(frames) +
                                " frames, more than maxFrames " +
                                std::to_string(options.maxFrames));
  const Eigen::VectorXd times =
      Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(frames), 0.0, path.endTime());
  result.path = path.sample(times);
  result.variance = decoder.variance(result.path);
  return result;
}

Eigen::MatrixXd continueWithCrbm(const Crbm& crbm, const Eigen::MatrixXd& motion, int fromFrame,
                                 int count, const CrbmGenerationOptions& options) {
  if (motion.cols() != crbm.inputDimension())
    throw std::invalid_argument("continuation: the motion has " + std::to_string(motion.cols()) +
                                " columns, the CRBM " + std::to_string(crbm.inputDimension()));
  if (fromFrame < 0 || fromFrame >= motion.rows())
    throw std::invalid_argument("continuation: frame " + std::to_string(fromFrame) +
                                " is not one of the motion's 0.." +
                                std::to_string(motion.rows() - 1));
  if (fromFrame + 1 < crbm.order)
    throw std::invalid_argument("continuation: the CRBM of order " + std::to_string(crbm.order) +
                                " needs " + std::to_string(crbm.order - 1) +
                                " frames before frame " + std::to_string(fromFrame));
  if (count < 1) throw std::invalid_argument("continuation: at least one frame is needed");
  const Eigen::MatrixXd seed = motion.middleRows(fromFrame + 1 - crbm.order, crbm.order);
  return generateCrbm(crbm, seed, count, options);
}

}  // namespace motionlab
