#pragma once
// A CLiFF-map from tracked people (seed §5; docs/methods/flow.md).

#include <string>
#include <vector>

#include "semmap/core/people_tracks.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/flow/cliff_options.hpp"

namespace semmap::flow {

struct CliffBuild {
  CliffMap map;
  std::size_t observations_in = 0;
  std::size_t observations_used = 0;   // finite position, speed and heading, speed >= 0
  std::size_t observations_moving = 0; // of those, at least still_speed_mps
  std::size_t lattice_nodes = 0;       // nodes looked at
  std::size_t time_reversals = 0;      // steps back in time within one person's track (see notes)
  std::vector<std::string> notes;      // what was dropped and why, why the map is empty
  double time_ms = 0.0;
};

// Observations with a non-finite value or a negative speed are dropped (counted in notes). A step
// back in time within a person's track is counted and noted but its observations are used: the
// map is time-independent and each observation carries its own speed and heading. No observations,
// or none with min_observations around it: an empty map and a note. Throws std::invalid_argument
// naming the field when options.Validate() fails.
CliffBuild build_cliff_map(const std::vector<PersonObservation>& observations, const CliffOptions& options);

}  // namespace semmap::flow
