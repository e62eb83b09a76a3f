#include "semmap/core/people_detections.hpp"

#include <string_view>
#include <utility>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/text_fields.hpp"

namespace semmap {
std::vector<PersonDetection> parse_people_detections_csv(const std::string& content, const std::string& file,
                                                         const ResourceLimits& limits) {
  std::vector<PersonDetection> detections;
  // Column indices; without a header the file is t,x,y.
  std::size_t columns = 3, t_col = 0, x_col = 1, y_col = 2, robot_col = std::string_view::npos;
  bool first = true;
  text::for_each_line(content, [&](std::string_view line, std::size_t line_no) {
    const std::vector<std::string_view> fields = text::split_commas(line);
    double value = 0.0;
    if (std::exchange(first, false) && !text::parse_finite(fields[0], value)) {
      // The header: where t, x, y (and robot_id) are.
      t_col = x_col = y_col = std::string_view::npos;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "t") t_col = i;
        if (fields[i] == "x") x_col = i;
        if (fields[i] == "y") y_col = i;
        if (fields[i] == "robot_id") robot_col = i;
      }
      if (t_col == std::string_view::npos || x_col == std::string_view::npos || y_col == std::string_view::npos) {
        throw ParseError(file, line_no, "a header must name the columns t, x and y (got '" + std::string(line) + "')");
      }
      columns = fields.size();
      return;
    }
    if (fields.size() != columns) {
      throw ParseError(file, line_no, "expected " + std::to_string(columns) + " comma-separated values, got " +
                                          std::to_string(fields.size()));
    }
    if (detections.size() >= limits.max_elements) {
      throw ParseError(file, line_no, "more than the limit max_elements = " + std::to_string(limits.max_elements) + " detections");
    }
    PersonDetection d;
    const std::pair<std::size_t, double*> numbers[] = {{t_col, &d.stamp_s}, {x_col, &d.x_m}, {y_col, &d.y_m}};
    for (const auto& [col, out] : numbers) {
      if (!text::parse_finite(fields[col], *out)) {
        throw ParseError(file, line_no, std::string(col == t_col ? "t" : col == x_col ? "x" : "y") +
                                            " is not a finite number: '" + std::string(fields[col]) + "'");
      }
    }
    if (robot_col != std::string_view::npos) d.robot_id = std::string(fields[robot_col]);
    detections.push_back(std::move(d));
  });
  return detections;
}

std::vector<PersonDetection> read_people_detections_csv(const std::string& path, const ResourceLimits& limits) {
  return parse_people_detections_csv(read_bounded_file(path, limits), path, limits);
}

}  // namespace semmap
