#pragma once
// The end-of-run report of a semantic map: one image per layer in one folder, a summary a person
// reads (one line per layer: counts, scores, files) and the same as JSON.
//
// Images (each only when its layer is there): occupancy.png (free white, occupied black, unknown
// grey, keyframe trajectory blue), decluttered.png (the decluttered map against the occupancy
// map: cells ROSE removed red), pick_slots.png (slots green over the occupancy map), flow.png
// (CLiFF-map arrows over the decluttered or occupancy map), storage.png (storage yellow, busy
// flow red crosses).

#include <optional>
#include <string>
#include <vector>

#include "semmap/report/semantic_map.hpp"
#include "semmap/report/truth_scores.hpp"

namespace semmap::report {

// Writes the images into `dir` (created when missing) and returns their paths. Throws
// std::runtime_error naming the file when one cannot be written.
std::vector<std::string> write_layer_images(const std::string& dir, const SemanticMap& map);

// One line per layer, e.g. "pick-slots   552 slots, 9 racks; F1 0.981 (P 0.99, R 0.97)"; a layer
// nobody published says so.
std::vector<std::string> summary_lines(const SemanticMap& map, const std::optional<TruthScores>& scores);

// {"robot_id", "layers": {...counts...}, "scores": {...} (with truth), "images": [...]}.
std::string summary_json(const SemanticMap& map, const std::optional<TruthScores>& scores,
                         const std::vector<std::string>& images);

}  // namespace semmap::report
