#include "semmap/places/rand_index.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace semmap::places {
namespace {
double pairs(double n) { return n * (n - 1.0) / 2.0; }
}  // namespace

double adjusted_rand_index(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("adjusted_rand_index: labellings of different sizes (" + std::to_string(a.size()) +
                                " and " + std::to_string(b.size()) + ")");
  }
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> row, column;
  for (std::size_t i = 0; i < a.size(); ++i) {
    joint[{a[i], b[i]}] += 1.0;
    row[a[i]] += 1.0;
    column[b[i]] += 1.0;
  }
  double index = 0.0, row_sum = 0.0, column_sum = 0.0;
  for (const auto& [key, n] : joint) index += pairs(n);
  for (const auto& [key, n] : row) row_sum += pairs(n);
  for (const auto& [key, n] : column) column_sum += pairs(n);
  const double total = pairs(static_cast<double>(a.size()));
  if (total <= 0.0) return 1.0;
  const double expected = row_sum * column_sum / total;
  const double maximum = 0.5 * (row_sum + column_sum);
  if (maximum == expected) return 1.0;  // both one group, or both all singletons
  return (index - expected) / (maximum - expected);
}

std::vector<int> label_ids(const std::vector<std::string>& labels) {
  std::map<std::string, int> ids;
  std::vector<int> out;
  out.reserve(labels.size());
  for (const std::string& l : labels) {
    auto [it, inserted] = ids.emplace(l, static_cast<int>(ids.size()));
    out.push_back(it->second);
  }
  return out;
}

}  // namespace semmap::places
