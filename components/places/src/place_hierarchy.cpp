#include "semmap/places/place_hierarchy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace semmap::places {
namespace {

using Descriptors = std::vector<Eigen::VectorXd>;

Eigen::VectorXd mean_of(const Descriptors& d, const std::vector<int>& scans) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(d[static_cast<std::size_t>(scans.front())].size());
  for (int s : scans) sum += d[static_cast<std::size_t>(s)];
  return sum / static_cast<double>(scans.size());
}

double spread_of(const Descriptors& d, const std::vector<int>& scans, const Eigen::VectorXd& centre) {
  double sum = 0.0;
  for (int s : scans) sum += (d[static_cast<std::size_t>(s)] - centre).norm();
  return sum / static_cast<double>(scans.size());
}

// k-means with k = 2 and k-means++ seeding; returns the two groups (either may be empty when the
// points are all identical).
std::array<std::vector<int>, 2> two_means(const Descriptors& d, const std::vector<int>& scans,
                                          const PlaceHierarchyOptions& options, std::mt19937& rng) {
  const auto at = [&](int i) -> const Eigen::VectorXd& { return d[static_cast<std::size_t>(scans[static_cast<std::size_t>(i)])]; };
  const int n = static_cast<int>(scans.size());
  std::array<Eigen::VectorXd, 2> centre;
  centre[0] = at(std::uniform_int_distribution<int>(0, n - 1)(rng));
  std::vector<double> d2(static_cast<std::size_t>(n));
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += d2[static_cast<std::size_t>(i)] = (at(i) - centre[0]).squaredNorm();
  if (!(total > 0.0)) return {scans, {}};
  double pick = std::uniform_real_distribution<double>(0.0, total)(rng);
  int second = n - 1;
  for (int i = 0; i < n; ++i) {
    pick -= d2[static_cast<std::size_t>(i)];
    if (pick <= 0.0 && d2[static_cast<std::size_t>(i)] > 0.0) {
      second = i;
      break;
    }
  }
  if (!(d2[static_cast<std::size_t>(second)] > 0.0)) {  // rounding at the end of the walk
    second = static_cast<int>(std::max_element(d2.begin(), d2.end()) - d2.begin());
  }
  centre[1] = at(second);

  std::vector<int> assignment(static_cast<std::size_t>(n), -1);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const int a = (at(i) - centre[1]).squaredNorm() < (at(i) - centre[0]).squaredNorm() ? 1 : 0;
      if (a != assignment[static_cast<std::size_t>(i)]) {
        assignment[static_cast<std::size_t>(i)] = a;
        changed = true;
      }
    }
    if (!changed) break;
    std::array<Eigen::VectorXd, 2> sum = {Eigen::VectorXd::Zero(centre[0].size()), Eigen::VectorXd::Zero(centre[0].size())};
    std::array<int, 2> count = {0, 0};
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::size_t>(assignment[static_cast<std::size_t>(i)]);
      sum[a] += at(i);
      ++count[a];
    }
    for (std::size_t k = 0; k < 2; ++k) {
      if (count[k] > 0) centre[k] = sum[k] / count[k];
    }
  }
  std::array<std::vector<int>, 2> groups;
  for (int i = 0; i < n; ++i) groups[static_cast<std::size_t>(assignment[static_cast<std::size_t>(i)])].push_back(scans[static_cast<std::size_t>(i)]);
  // Child 0 is the larger group (ties: the one holding the lower scan index), so the order does
  // not depend on which centre the seeding picked first.
  if (groups[1].size() > groups[0].size() ||
      (groups[1].size() == groups[0].size() && !groups[1].empty() && groups[1].front() < groups[0].front())) {
    std::swap(groups[0], groups[1]);
  }
  return groups;
}

// Keeps the nodes reachable from the root when splits at or below delta are undone, renumbers
// them depth first (left child first), and fills categories and paths.
PlaceCategories collect(const std::vector<PlaceNode>& source, std::size_t scan_count, double delta) {
  PlaceCategories out;
  out.delta = delta;
  out.category_of_scan.assign(scan_count, -1);
  out.path_of_scan.assign(scan_count, {});
  if (source.empty()) return out;
  struct Item {
    int source_id, parent;
    std::vector<int> path;
  };
  std::vector<Item> stack = {{0, -1, {}}};
  while (!stack.empty()) {
    Item item = std::move(stack.back());
    stack.pop_back();
    PlaceNode node = source[static_cast<std::size_t>(item.source_id)];
    const int id = static_cast<int>(out.nodes.size());
    node.parent = item.parent;
    node.depth = static_cast<int>(item.path.size());
    if (item.parent >= 0) out.nodes[static_cast<std::size_t>(item.parent)].children.push_back(id);
    const std::vector<int> source_children = node.children;
    node.children.clear();
    const bool split = source_children.size() == 2 && node.split_distance > delta;
    if (!split) {
      node.category = out.category_count();
      out.leaf_of_category.push_back(id);
      for (int s : node.scans) {
        out.category_of_scan[static_cast<std::size_t>(s)] = node.category;
        out.path_of_scan[static_cast<std::size_t>(s)] = item.path;
      }
    }
    out.nodes.push_back(std::move(node));
    if (split) {
      // Right pushed first so the left child is numbered first.
      for (int k = 1; k >= 0; --k) {
        std::vector<int> path = item.path;
        path.push_back(k);
        stack.push_back({source_children[static_cast<std::size_t>(k)], id, std::move(path)});
      }
    }
  }
  return out;
}

int count_at(const PlaceCategories& c, double delta) {
  int count = 0;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const PlaceNode& node = c.nodes[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (node.children.size() == 2 && node.split_distance > delta) {
      stack.push_back(node.children[0]);
      stack.push_back(node.children[1]);
    } else {
      ++count;
    }
  }
  return count;
}

}  // namespace

PlaceCategories categorise_places(const std::vector<Eigen::VectorXd>& descriptors, double delta,
                                  const PlaceHierarchyOptions& options) {
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw std::invalid_argument("place categorisation: delta must be a finite number > 0 (got " + std::to_string(delta) +
                                "); smaller delta gives more categories");
  }
  if (options.max_iterations < 1) throw std::invalid_argument("place categorisation: max_iterations must be >= 1");
  for (const Eigen::VectorXd& d : descriptors) {
    if (d.size() != descriptors.front().size()) {
      throw std::invalid_argument("place categorisation: descriptors of different sizes (" +
                                  std::to_string(descriptors.front().size()) + " and " + std::to_string(d.size()) + ")");
    }
  }
  if (descriptors.empty()) return collect({}, 0, delta);

  std::vector<PlaceNode> nodes(1);
  nodes[0].scans.resize(descriptors.size());
  for (std::size_t i = 0; i < descriptors.size(); ++i) nodes[0].scans[i] = static_cast<int>(i);
  std::vector<int> pending = {0};
  while (!pending.empty()) {
    const int id = pending.back();
    pending.pop_back();
    PlaceNode& node = nodes[static_cast<std::size_t>(id)];
    node.centre = mean_of(descriptors, node.scans);
    node.spread = spread_of(descriptors, node.scans, node.centre);
    if (node.scans.size() < 2 || !(node.spread > 0.0)) continue;
    // Seeded from the node's own scans, so a node's split does not depend on how deep its siblings
    // were split first: categorising at a larger delta gives a prefix of the same tree.
    std::seed_seq node_seed{options.seed, static_cast<std::uint32_t>(node.scans.size()),
                            static_cast<std::uint32_t>(node.scans.front()),
                            static_cast<std::uint32_t>(node.scans[node.scans.size() / 2]),
                            static_cast<std::uint32_t>(node.scans.back())};
    std::mt19937 rng(node_seed);
    auto groups = two_means(descriptors, node.scans, options, rng);
    if (groups[1].empty()) continue;
    node.split_distance = (mean_of(descriptors, groups[0]) - mean_of(descriptors, groups[1])).norm();
    if (!(node.split_distance > delta)) continue;
    for (std::size_t k = 0; k < 2; ++k) {
      PlaceNode child;
      child.parent = id;
      child.scans = std::move(groups[k]);
      nodes.push_back(std::move(child));
      nodes[static_cast<std::size_t>(id)].children.push_back(static_cast<int>(nodes.size()) - 1);
    }
    pending.push_back(nodes[static_cast<std::size_t>(id)].children[1]);
    pending.push_back(nodes[static_cast<std::size_t>(id)].children[0]);
  }
  return collect(nodes, descriptors.size(), delta);
}

PlaceCategories cut_places(const PlaceCategories& categories, double delta) {
  if (!(delta >= categories.delta)) {
    throw std::invalid_argument("cut_places: delta " + std::to_string(delta) + " is below the tree's " +
                                std::to_string(categories.delta) + ": categorise again");
  }
  return collect(categories.nodes, categories.category_of_scan.size(), delta);
}

std::vector<double> split_distances(const PlaceCategories& categories) {
  std::vector<double> out;
  for (const PlaceNode& node : categories.nodes) {
    if (node.children.size() == 2) out.push_back(node.split_distance);
  }
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

double delta_for_category_count(const PlaceCategories& categories, int count) {
  if (categories.nodes.empty()) return -1.0;
  // The count is constant between consecutive split distances (it changes just below each) and does
  // not grow with delta, so the deltas giving `count` form one range [lo, hi): the edges are the
  // tree's own delta and the distinct split distances, ascending.
  std::vector<double> edges = split_distances(categories);
  edges.push_back(categories.delta);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::size_t first = edges.size(), last = edges.size();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i] < categories.delta || count_at(categories, edges[i]) != count) continue;
    if (first == edges.size()) first = i;
    last = i;
  }
  if (first == edges.size()) return -1.0;
  // The middle of the range, so a delta printed to a few digits still gives the count; above the
  // largest split distance (one category) the range is open: 1.1 times its lower edge.
  if (last + 1 == edges.size()) return 1.1 * edges[first];
  return 0.5 * (edges[first] + edges[last + 1]);
}

}  // namespace semmap::places
