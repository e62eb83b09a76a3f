#pragma once
// Adjusted Rand index (Hubert & Arabie 1985) between two labellings of the same items: 1 for
// identical partitions (up to renaming), about 0 for independent ones, can be negative.

#include <string>
#include <vector>

namespace semmap::places {

// Throws std::invalid_argument when the sizes differ. Fewer than two items, or both labellings
// one group each: 1 (the partitions agree trivially).
double adjusted_rand_index(const std::vector<int>& a, const std::vector<int>& b);

// Labels as strings (e.g. "in_aisle") mapped to integers in order of first appearance.
std::vector<int> label_ids(const std::vector<std::string>& labels);

}  // namespace semmap::places
