#include "semmap/places/place_labels.hpp"

#include <algorithm>
#include <set>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/text_fields.hpp"
#include "semmap/places/rand_index.hpp"

namespace semmap::places {

PlaceLabels read_place_labels(const std::string& path, const ResourceLimits& limits) {
  // A fifo, a device or a huge file is refused naming it (read_bounded_file throws ParseError).
  const std::string text = read_bounded_file(path, limits);
  PlaceLabels out;
  std::vector<std::string> header;
  std::size_t seq_col = 0;
  text::for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    const std::vector<std::string_view> cells = text::split_commas(line);
    if (header.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) throw ParseError(path, line_no, "column " + std::to_string(i + 1) + " has no name");
        if (std::find(header.begin(), header.end(), cells[i]) != header.end()) {
          throw ParseError(path, line_no, "column \"" + std::string(cells[i]) + "\" appears twice");
        }
        header.emplace_back(cells[i]);
        if (cells[i] != "seq" && cells[i] != "stamp_ns") out.columns.emplace_back(cells[i]);
      }
      const auto seq_it = std::find(header.begin(), header.end(), "seq");
      if (seq_it == header.end()) throw ParseError(path, line_no, "the header has no \"seq\" column");
      seq_col = static_cast<std::size_t>(seq_it - header.begin());
      return;
    }
    if (cells.size() != header.size()) {
      throw ParseError(path, line_no,
                       std::to_string(cells.size()) + " fields, the header has " + std::to_string(header.size()));
    }
    std::uint64_t seq = 0;
    if (!text::parse_unsigned(cells[seq_col], seq)) {
      throw ParseError(path, line_no, "seq \"" + std::string(cells[seq_col]) + "\" is not a whole number >= 0");
    }
    if (out.by_seq.count(seq)) throw ParseError(path, line_no, "seq " + std::string(cells[seq_col]) + " appears twice");
    auto& row = out.by_seq[seq];
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (cells[i].empty()) throw ParseError(path, line_no, header[i] + " is empty");
      row[header[i]] = std::string(cells[i]);
    }
  });
  if (header.empty()) throw ParseError(path, 1, "empty: expected a header such as seq,stamp_ns,region,aisle");
  return out;
}

std::optional<LabelAgreement> agreement_at_label_count(const PlaceCategories& tree, const std::vector<int>& truth) {
  LabelAgreement out;
  out.labels = static_cast<int>(std::set<int>(truth.begin(), truth.end()).size());
  const int most = static_cast<int>(tree.category_count());
  for (int count = out.labels; count <= most; ++count) {
    const double delta = delta_for_category_count(tree, count);
    if (delta <= 0) continue;
    const PlaceCategories cut = cut_places(tree, delta);
    out.categories = cut.category_count();
    out.delta = delta;
    out.ari = adjusted_rand_index(cut.category_of_scan, truth);
    return out;
  }
  return std::nullopt;
}

}  // namespace semmap::places
