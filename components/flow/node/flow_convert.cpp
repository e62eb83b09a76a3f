#include "flow_convert.hpp"

namespace semmap::flow {

void to_msg(const CliffMap& map, const std::string& robot_id, std::int64_t stamp_ns, std::uint32_t version,
            std::uint64_t observations, msg::FlowMap& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(stamp_ns);
  out.header().frame_id("map");
  out.version(version);
  out.observations(observations);
  out.grid(map.grid_m);
  out.radius(map.radius_m);
  out.locations().resize(map.locations.size());
  for (std::size_t i = 0; i < map.locations.size(); ++i) {
    const CliffLocation& l = map.locations[i];
    msg::FlowLocation& m = out.locations()[i];
    m.x(l.position_m.x());
    m.y(l.position_m.y());
    m.p(l.p);
    m.q(l.q);
    m.components().resize(l.components.size());
    for (std::size_t j = 0; j < l.components.size(); ++j) {
      const CliffComponent& c = l.components[j];
      msg::FlowComponent& mc = m.components()[j];
      mc.weight(c.weight);
      mc.heading(c.heading_rad);
      mc.speed(c.speed_mps);
      mc.cov_heading_heading(c.covariance(0, 0));
      mc.cov_heading_speed(c.covariance(0, 1));
      mc.cov_speed_speed(c.covariance(1, 1));
    }
  }
}

CliffMap from_msg(const msg::FlowMap& message) {
  CliffMap map;
  map.grid_m = message.grid();
  map.radius_m = message.radius();
  map.locations.reserve(message.locations().size());
  for (const msg::FlowLocation& m : message.locations()) {
    CliffLocation l;
    l.position_m = {m.x(), m.y()};
    l.p = m.p();
    l.q = m.q();
    for (const msg::FlowComponent& mc : m.components()) {
      CliffComponent c;
      c.weight = mc.weight();
      c.heading_rad = mc.heading();
      c.speed_mps = mc.speed();
      c.covariance << mc.cov_heading_heading(), mc.cov_heading_speed(), mc.cov_heading_speed(), mc.cov_speed_speed();
      l.components.push_back(c);
    }
    map.locations.push_back(std::move(l));
  }
  return map;
}

}  // namespace semmap::flow
