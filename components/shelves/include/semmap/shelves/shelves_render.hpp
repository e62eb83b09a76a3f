#pragma once
// The shelf detection as people check it: the map's structure in the pole band from above (light
// grey), pole clusters not in any rack (dark grey dots), each rack's poles and box and its
// pick-slots as boxes in the rack's colour, north (map +y) up.

#include <string>
#include <vector>

#include "semmap/core/pick_slots.hpp"
#include "semmap/shelves/shelf_detector.hpp"

namespace semmap::shelves {

// slots: what is written (detection after edits). The longest side at most max_pixels (10 cm per
// pixel or finer). Throws std::runtime_error when the file cannot be written.
void write_shelves_png(const std::string& path, const ShelfDetection& detection, const std::vector<PickSlot>& slots,
                       int max_pixels = 3000);

}  // namespace semmap::shelves
