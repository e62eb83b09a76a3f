#pragma once
// DeclutterResult <-> msg::DeclutteredGrid (the grid fields as runtime's OccupancyGrid conversion).

#include <semmap/msg/DeclutteredGrid.h>

#include <cstdint>
#include <string>

#include "semmap/declutter/declutter.hpp"

namespace semmap::declutter {

void to_msg(const DeclutterResult& result, const std::string& robot_id, std::int64_t stamp_ns, std::uint64_t input_version,
            msg::DeclutteredGrid& out);

// The decluttered grid and the summary fields (score, removed mask, timings are not carried).
// Throws std::invalid_argument for a cell outside 0..100/255 or an inconsistent grid.
DeclutterResult from_msg(const msg::DeclutteredGrid& in);

}  // namespace semmap::declutter
