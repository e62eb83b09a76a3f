#include "declutter_convert.hpp"

#include <semmap/msg/OccupancyGrid.h>

#include "semmap/runtime/convert.hpp"

namespace semmap::declutter {

void to_msg(const DeclutterResult& r, const std::string& robot_id, std::int64_t stamp_ns, std::uint64_t input_version,
            msg::DeclutteredGrid& out) {
  msg::OccupancyGrid grid;  // the grid fields through the one OccupancyGrid conversion
  runtime::to_msg(r.decluttered, robot_id, stamp_ns, grid);
  out.robot_id(grid.robot_id());
  out.header(grid.header());
  out.input_version(input_version);
  out.resolution_m(grid.resolution_m());
  out.width(grid.width());
  out.height(grid.height());
  out.origin(grid.origin());
  out.cells(std::move(grid.cells()));
  out.threshold(r.threshold);
  out.threshold_automatic(r.threshold_automatic);
  out.directions_rad(r.directions_rad);
  out.occupied_cells(static_cast<std::uint32_t>(r.occupied_cells));
  out.removed_cells(static_cast<std::uint32_t>(r.removed_cells));
}

DeclutterResult from_msg(const msg::DeclutteredGrid& in) {
  msg::OccupancyGrid grid;
  grid.robot_id(in.robot_id());
  grid.header(in.header());
  grid.resolution_m(in.resolution_m());
  grid.width(in.width());
  grid.height(in.height());
  grid.origin(in.origin());
  grid.cells(in.cells());
  DeclutterResult r;
  r.decluttered = runtime::from_msg(grid);
  r.threshold = in.threshold();
  r.threshold_automatic = in.threshold_automatic();
  r.directions_rad = in.directions_rad();
  r.occupied_cells = in.occupied_cells();
  r.removed_cells = in.removed_cells();
  return r;
}

}  // namespace semmap::declutter
