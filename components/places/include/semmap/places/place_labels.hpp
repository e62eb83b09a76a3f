#pragma once
// Ground-truth place labels and the agreement of a categorisation with them (docs/methods/places.md,
// "Evaluation"): the simulator's robotK/places.csv, or any CSV with a header naming a "seq" column,
// and the adjusted Rand index at the labels' own category count.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/resource_limits.hpp"
#include "semmap/places/place_hierarchy.hpp"

namespace semmap::places {

struct PlaceLabels {
  std::vector<std::string> columns;  // the label columns, in file order (not seq, not stamp_ns)
  std::map<std::uint64_t, std::map<std::string, std::string>> by_seq;  // seq -> column -> label
};

// Read strictly: fields trimmed (CRLF reads as LF), seq a whole number, every row as many fields
// as the header, no empty label, no seq twice, no column twice. Throws ParseError naming file and line.
PlaceLabels read_place_labels(const std::string& path, const ResourceLimits& limits = default_resource_limits());

struct LabelAgreement {
  int labels = 0;      // distinct labels among the scans
  int categories = 0;  // categories of the cut that was scored
  double delta = 0.0;  // the cut's delta (the middle of its range)
  double ari = 0.0;    // adjusted Rand index of that cut against the labels
};

// The categorisation cut at the labels' own count (or, where the tree jumps over it, the fewest
// categories above it) and scored by the adjusted Rand index. `tree` must be categorised finely
// enough to hold that many categories; nullopt when it holds fewer. truth: one label id per scan.
std::optional<LabelAgreement> agreement_at_label_count(const PlaceCategories& tree, const std::vector<int>& truth);

}  // namespace semmap::places
