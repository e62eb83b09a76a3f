#pragma once
// Hierarchical k-means++ over scan descriptors (seed section 6): the root holds every scan; a node
// is split in two by k-means (k = 2, k-means++ seeding from a fixed seed, so the same input gives
// the same tree) and the split is kept only while the two children's centres are farther apart
// than the sensitivity delta (descriptor units: Euclidean distance of normalised NDT histograms).
// Smaller delta: more categories; delta -> 0: one category per distinct scan (identical scans
// cannot be split); delta above the largest split distance: one category. The leaves are the
// categories, numbered left to right (docs/methods/places.md).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace semmap::places {

struct PlaceNode {
  int parent = -1;                   // -1 at the root
  std::vector<int> children;         // empty (a category) or two node ids
  std::vector<int> scans;            // scan indices under this node
  Eigen::VectorXd centre;            // mean descriptor of its scans
  double spread = 0.0;               // mean distance of its scans to the centre
  double split_distance = 0.0;       // distance of the children's centres; 0 for a leaf that cannot split
  int depth = 0;
  int category = -1;                 // leaf: its category; internal: -1
};

struct PlaceCategories {
  double delta = 0.0;
  std::vector<PlaceNode> nodes;              // nodes[0] is the root (when there is any scan)
  std::vector<int> category_of_scan;         // per scan
  std::vector<std::vector<int>> path_of_scan;  // per scan: child index (0/1) at each level from the root
  std::vector<int> leaf_of_category;         // node id of each category's leaf
  int category_count() const { return static_cast<int>(leaf_of_category.size()); }
};

struct PlaceHierarchyOptions {
  int max_iterations = 100;   // Lloyd iterations per split (converges in a handful on real data)
  std::uint32_t seed = 1;     // k-means++ seeding
};

// Categorises the descriptors (all the same size). No descriptor: no node, no category. Throws
// std::invalid_argument when delta <= 0 (or is not finite) or the descriptor sizes differ.
PlaceCategories categorise_places(const std::vector<Eigen::VectorXd>& descriptors, double delta,
                                  const PlaceHierarchyOptions& options = {});

// The categorisation the same tree gives at a larger delta (a prefix of the tree): cheaper than
// categorising again. Throws std::invalid_argument when delta < categories.delta.
PlaceCategories cut_places(const PlaceCategories& categories, double delta);

// Split distances of the internal nodes, descending: cutting just below the k-th gives k + 1
// categories (when the distances are distinct and each child's split is not larger than its parent's).
std::vector<double> split_distances(const PlaceCategories& categories);

// A delta that gives `count` categories with this tree: the middle of the range of such deltas
// (1.1 times its lower edge when the range is open above, i.e. for one category), so that it keeps
// the count when printed to 6 significant digits; -1 when no delta in [categories.delta, inf) does.
double delta_for_category_count(const PlaceCategories& categories, int count);

}  // namespace semmap::places
