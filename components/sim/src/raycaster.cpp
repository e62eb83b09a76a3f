#include "semmap/sim/raycaster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace semmap::sim {

// A node: its world bounds (padded outwards, so that rounding never culls a box the exact test
// would hit) and either its boxes (a leaf: packed_[first, first + count)) or its children (the
// left child is the next node, the right child is node `first`). Bounds are lo x y z, hi x y z.
struct alignas(64) Raycaster::Node {
  double bounds[6];
  std::int32_t first;
  std::int32_t count;  // 0 for an inner node
};

struct Raycaster::PackedBox {
  double cx, cy, cz;  // centre
  double hx, hy, hz;  // half size
  double cos_yaw, sin_yaw;
  std::int32_t index;  // in boxes_
  SurfaceLabel label;
  bool axis_aligned;  // yaw 0: the box frame is the map frame shifted, no rotation needed
};

namespace {

using Node = Raycaster::Node;
using PackedBox = Raycaster::PackedBox;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Direction components smaller than this are taken as parallel to the slab: their inverse would
// overflow, and a product 0 * inf would give NaN.
constexpr double kTiny = 1e-300;
constexpr int kMaxLeafBoxes = 4;
constexpr int kBins = 16;
constexpr int kStackSize = 128;
constexpr int kMaxSahDepth = 64;  // deeper, splits are at the median: depth <= 64 + 31 < kStackSize
constexpr std::size_t kDynamicChunk = 64;
constexpr std::uint64_t kFloorKey = std::numeric_limits<std::uint64_t>::max() - 1;
constexpr std::uint64_t kNoKey = std::numeric_limits<std::uint64_t>::max();

// One ray with what every node and box test needs.
struct Ray {
  double o[3];
  double d[3];
  double inv[3];       // 1 / d, 0 where |d| < kTiny (those axes take the parallel branch)
  double node_inv[3];  // 1 / d with |d| clamped to >= kTiny: finite, so node tests never see NaN
  int near_bound[3];   // index into Node::bounds of the entry plane per axis
  int far_bound[3];
};

Ray make_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  Ray r{};
  for (int a = 0; a < 3; ++a) {
    r.o[a] = origin[a];
    r.d[a] = direction[a];
    const bool parallel = std::abs(r.d[a]) < kTiny;
    r.inv[a] = parallel ? 0.0 : 1.0 / r.d[a];
    r.node_inv[a] = 1.0 / (parallel ? std::copysign(kTiny, r.d[a]) : r.d[a]);
    r.near_bound[a] = r.node_inv[a] >= 0.0 ? a : a + 3;
    r.far_bound[a] = r.node_inv[a] >= 0.0 ? a + 3 : a;
  }
  return r;
}

// Closest candidate so far: range and key. Keys order exact ties: static box i -> i, dynamic box j
// -> static count + j, floor, none.
struct Best {
  double t;
  std::uint64_t key;
  bool improves(double t_new, std::uint64_t key_new) const { return t_new < t || (t_new == t && key_new < key); }
};

PackedBox pack(const Box& box, std::int32_t index) {
  PackedBox p{};
  p.cx = box.center_m.x();
  p.cy = box.center_m.y();
  p.cz = box.center_m.z();
  p.hx = std::abs(box.half_size_m.x());
  p.hy = std::abs(box.half_size_m.y());
  p.hz = std::abs(box.half_size_m.z());
  p.axis_aligned = box.yaw_rad == 0.0;
  p.cos_yaw = p.axis_aligned ? 1.0 : std::cos(box.yaw_rad);
  p.sin_yaw = p.axis_aligned ? 0.0 : std::sin(box.yaw_rad);
  p.index = index;
  p.label = box.label;
  return p;
}

// Narrows [t0, t1] by one slab |x| <= h of the box frame; false when a parallel ray is outside it.
inline bool slab(double o, double d, double inv, double h, double& t0, double& t1) {
  if (std::abs(d) < kTiny) return o >= -h && o <= h;
  double a = (-h - o) * inv;
  double b = (h - o) * inv;
  if (a > b) std::swap(a, b);
  t0 = std::max(t0, a);
  t1 = std::min(t1, b);
  return true;
}

// The ray's parameter interval [t0, t1] inside the box (false when it misses the box's lines).
inline bool box_interval(const PackedBox& b, const Ray& r, double& t0, double& t1) {
  const double px = r.o[0] - b.cx;
  const double py = r.o[1] - b.cy;
  const double pz = r.o[2] - b.cz;
  t0 = -kInf;
  t1 = kInf;
  if (b.axis_aligned) {
    if (!slab(px, r.d[0], r.inv[0], b.hx, t0, t1) || !slab(py, r.d[1], r.inv[1], b.hy, t0, t1)) return false;
  } else {
    // Into the box frame: rotate by -yaw about z.
    const double lx = b.cos_yaw * px + b.sin_yaw * py;
    const double ly = -b.sin_yaw * px + b.cos_yaw * py;
    const double ldx = b.cos_yaw * r.d[0] + b.sin_yaw * r.d[1];
    const double ldy = -b.sin_yaw * r.d[0] + b.cos_yaw * r.d[1];
    const double ilx = std::abs(ldx) < kTiny ? 0.0 : 1.0 / ldx;
    const double ily = std::abs(ldy) < kTiny ? 0.0 : 1.0 / ldy;
    if (!slab(lx, ldx, ilx, b.hx, t0, t1) || !slab(ly, ldy, ily, b.hy, t0, t1)) return false;
  }
  if (!slab(pz, r.d[2], r.inv[2], b.hz, t0, t1)) return false;
  return t0 <= t1;
}

// Offers box b's entry (front face) to `best`; boxes entered at or before `lower` are passed through.
inline void test_box(const PackedBox& b, std::uint64_t key, const Ray& r, double lower, Best& best) {
  double t0 = 0.0;
  double t1 = 0.0;
  if (box_interval(b, r, t0, t1) && t0 > lower && best.improves(t0, key)) best = {t0, key};
}

// Entry range of the ray into the node's bounds clipped to [lower, best]; false when empty.
inline bool node_hit(const Node& n, const Ray& r, double lower, double best_t, double& t_near) {
  const double nx = (n.bounds[r.near_bound[0]] - r.o[0]) * r.node_inv[0];
  const double ny = (n.bounds[r.near_bound[1]] - r.o[1]) * r.node_inv[1];
  const double nz = (n.bounds[r.near_bound[2]] - r.o[2]) * r.node_inv[2];
  const double fx = (n.bounds[r.far_bound[0]] - r.o[0]) * r.node_inv[0];
  const double fy = (n.bounds[r.far_bound[1]] - r.o[1]) * r.node_inv[1];
  const double fz = (n.bounds[r.far_bound[2]] - r.o[2]) * r.node_inv[2];
  t_near = std::max(std::max(nx, ny), std::max(nz, lower));
  const double t_far = std::min(std::min(fx, fy), std::min(fz, best_t));
  return t_near <= t_far;
}

void offer_floor(const Ray& r, double lower, Best& best) {
  if (r.o[2] > 0.0 && r.d[2] < 0.0) {
    const double t = -r.o[2] / r.d[2];
    if (t > lower && best.improves(t, kFloorKey)) best = {t, kFloorKey};
  }
}

// ---- Building -------------------------------------------------------------------------------

struct BuildItem {
  double lo[3];
  double hi[3];
  double centre[3];
  std::int32_t index;
};

struct Bounds {
  double lo[3] = {kInf, kInf, kInf};
  double hi[3] = {-kInf, -kInf, -kInf};
  void grow(const double* lo_in, const double* hi_in) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], lo_in[a]);
      hi[a] = std::max(hi[a], hi_in[a]);
    }
  }
  void grow(const Bounds& b) { grow(b.lo, b.hi); }
  double half_area() const {
    if (lo[0] > hi[0]) return 0.0;
    const double dx = hi[0] - lo[0];
    const double dy = hi[1] - lo[1];
    const double dz = hi[2] - lo[2];
    return dx * dy + dy * dz + dz * dx;
  }
};

BuildItem world_bounds(const Box& box, std::int32_t index) {
  const double c = std::abs(std::cos(box.yaw_rad));
  const double s = std::abs(std::sin(box.yaw_rad));
  const double hx = std::abs(box.half_size_m.x());
  const double hy = std::abs(box.half_size_m.y());
  const double hz = std::abs(box.half_size_m.z());
  const double ex = box.yaw_rad == 0.0 ? hx : c * hx + s * hy;
  const double ey = box.yaw_rad == 0.0 ? hy : s * hx + c * hy;
  const double e[3] = {ex, ey, hz};
  BuildItem item{};
  for (int a = 0; a < 3; ++a) {
    const double m = box.center_m[a];
    item.lo[a] = m - e[a];
    item.hi[a] = m + e[a];
    item.centre[a] = m;
  }
  item.index = index;
  return item;
}

class Builder {
 public:
  Builder(std::vector<BuildItem>& items, std::vector<Node>& nodes) : items_(items), nodes_(nodes) {}

  std::int32_t build(std::size_t begin, std::size_t end, int depth) {
    const auto node_index = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
    Bounds bounds;
    Bounds centres;
    for (std::size_t i = begin; i < end; ++i) {
      bounds.grow(items_[i].lo, items_[i].hi);
      centres.grow(items_[i].centre, items_[i].centre);
    }
    set_bounds(nodes_[static_cast<std::size_t>(node_index)], bounds);
    const std::size_t n = end - begin;

    std::size_t mid = begin;
    if (n > 1) mid = depth < kMaxSahDepth ? sah_split(begin, end, bounds, centres) : median_split(begin, end, centres);
    if (mid == begin) {  // a leaf
      Node& node = nodes_[static_cast<std::size_t>(node_index)];
      node.first = static_cast<std::int32_t>(begin);
      node.count = static_cast<std::int32_t>(n);
      return node_index;
    }
    build(begin, mid, depth + 1);
    const std::int32_t right = build(mid, end, depth + 1);
    Node& node = nodes_[static_cast<std::size_t>(node_index)];
    node.first = right;
    node.count = 0;
    return node_index;
  }

 private:
  static void set_bounds(Node& node, const Bounds& b) {
    for (int a = 0; a < 3; ++a) {
      node.bounds[a] = b.lo[a] - (1e-9 + 1e-9 * std::abs(b.lo[a]));
      node.bounds[a + 3] = b.hi[a] + (1e-9 + 1e-9 * std::abs(b.hi[a]));
    }
  }

  static int bin_of(double c, double lo, double scale) {
    return std::clamp(static_cast<int>((c - lo) * scale), 0, kBins - 1);
  }

  // Binned SAH split; returns the first index of the right part, or `begin` for a leaf.
  std::size_t sah_split(std::size_t begin, std::size_t end, const Bounds& bounds, const Bounds& centres) {
    const std::size_t n = end - begin;
    double best_cost = kInf;
    int best_axis = -1;
    int best_bin = 0;
    for (int a = 0; a < 3; ++a) {
      const double extent = centres.hi[a] - centres.lo[a];
      if (!(extent > 0.0)) continue;
      const double scale = kBins / extent;
      std::array<Bounds, kBins> bin_bounds{};
      std::array<std::size_t, kBins> bin_count{};
      for (std::size_t i = begin; i < end; ++i) {
        const int b = bin_of(items_[i].centre[a], centres.lo[a], scale);
        bin_bounds[static_cast<std::size_t>(b)].grow(items_[i].lo, items_[i].hi);
        ++bin_count[static_cast<std::size_t>(b)];
      }
      // right_area[k], right_count[k]: bins k .. kBins-1.
      std::array<double, kBins> right_area{};
      std::array<std::size_t, kBins> right_count{};
      Bounds acc;
      std::size_t cnt = 0;
      for (int k = kBins - 1; k > 0; --k) {
        acc.grow(bin_bounds[static_cast<std::size_t>(k)]);
        cnt += bin_count[static_cast<std::size_t>(k)];
        right_area[static_cast<std::size_t>(k)] = acc.half_area();
        right_count[static_cast<std::size_t>(k)] = cnt;
      }
      Bounds left;
      std::size_t left_count = 0;
      for (int k = 1; k < kBins; ++k) {  // split before bin k
        left.grow(bin_bounds[static_cast<std::size_t>(k - 1)]);
        left_count += bin_count[static_cast<std::size_t>(k - 1)];
        const std::size_t rc = right_count[static_cast<std::size_t>(k)];
        if (left_count == 0 || rc == 0) continue;
        const double cost = left.half_area() * static_cast<double>(left_count) +
                            right_area[static_cast<std::size_t>(k)] * static_cast<double>(rc);
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = a;
          best_bin = k;
        }
      }
    }
    if (best_axis < 0) {
      // All centres coincide: no plane separates them; split by count if a leaf would be too big.
      return n > static_cast<std::size_t>(kMaxLeafBoxes) ? begin + n / 2 : begin;
    }
    // Cost model: one node visit costs as much as one box test.
    const double area = bounds.half_area();
    const double split_cost = 1.0 + (area > 0.0 ? best_cost / area : static_cast<double>(n));
    if (n <= static_cast<std::size_t>(kMaxLeafBoxes) && static_cast<double>(n) <= split_cost) return begin;
    const double lo = centres.lo[best_axis];
    const double scale = kBins / (centres.hi[best_axis] - lo);
    const auto it = std::partition(items_.begin() + static_cast<std::ptrdiff_t>(begin),
                                   items_.begin() + static_cast<std::ptrdiff_t>(end), [&](const BuildItem& item) {
                                     return bin_of(item.centre[best_axis], lo, scale) < best_bin;
                                   });
    return static_cast<std::size_t>(it - items_.begin());
  }

  // Object median along the widest centre axis (bounds the depth of degenerate inputs).
  std::size_t median_split(std::size_t begin, std::size_t end, const Bounds& centres) {
    const std::size_t n = end - begin;
    if (n <= static_cast<std::size_t>(kMaxLeafBoxes)) return begin;
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (centres.hi[a] - centres.lo[a] > centres.hi[axis] - centres.lo[axis]) axis = a;
    }
    const std::size_t mid = begin + n / 2;
    std::nth_element(items_.begin() + static_cast<std::ptrdiff_t>(begin),
                     items_.begin() + static_cast<std::ptrdiff_t>(mid),
                     items_.begin() + static_cast<std::ptrdiff_t>(end),
                     [axis](const BuildItem& x, const BuildItem& y) { return x.centre[axis] < y.centre[axis]; });
    return mid;
  }

  std::vector<BuildItem>& items_;
  std::vector<Node>& nodes_;
};

// Nearest static box along the ray through the hierarchy, nearer child first.
void traverse(const std::vector<Node>& node_array, const std::vector<PackedBox>& boxes, const Ray& r, double lower,
              Best& best) {
  const Node* nodes = node_array.data();
  const PackedBox* packed = boxes.data();
  struct Entry {
    std::int32_t node;
    double t_near;
  };
  std::array<Entry, kStackSize> stack;
  int sp = 0;
  double t_root = 0.0;
  if (!node_hit(nodes[0], r, lower, best.t, t_root)) return;
  std::int32_t current = 0;
  while (true) {
    const Node& node = nodes[current];
    if (node.count > 0) {
      const PackedBox* b = packed + node.first;
      for (std::int32_t k = 0; k < node.count; ++k) {
        test_box(b[k], static_cast<std::uint64_t>(b[k].index), r, lower, best);
      }
    } else {
      std::int32_t left = current + 1;
      std::int32_t right = node.first;
      double t_left = 0.0;
      double t_right = 0.0;
      const bool hit_left = node_hit(nodes[left], r, lower, best.t, t_left);
      const bool hit_right = node_hit(nodes[right], r, lower, best.t, t_right);
      if (hit_left && hit_right) {
        if (t_right < t_left) {
          std::swap(left, right);
          std::swap(t_left, t_right);
        }
        stack[static_cast<std::size_t>(sp++)] = {right, t_right};
        current = left;
        continue;
      }
      if (hit_left || hit_right) {
        current = hit_left ? left : right;
        continue;
      }
    }
    // Next from the stack, skipping nodes that start beyond the best hit found since.
    while (true) {
      if (sp == 0) return;
      const Entry& e = stack[static_cast<std::size_t>(--sp)];
      if (e.t_near <= best.t) {
        current = e.node;
        break;
      }
    }
  }
}

void offer_dynamic(std::span<const PackedBox> packed, std::uint64_t key0, const Ray& r, double lower, Best& best) {
  for (const PackedBox& b : packed) test_box(b, key0 + static_cast<std::uint64_t>(b.index), r, lower, best);
}

// Packs dynamic boxes [begin, begin + chunk.size()) into `chunk` (indices relative to the span).
std::span<const PackedBox> pack_chunk(std::span<const Box> dynamic_boxes, std::size_t begin,
                                      std::array<PackedBox, kDynamicChunk>& chunk) {
  const std::size_t n = std::min(kDynamicChunk, dynamic_boxes.size() - begin);
  for (std::size_t i = 0; i < n; ++i) chunk[i] = pack(dynamic_boxes[begin + i], static_cast<std::int32_t>(begin + i));
  return {chunk.data(), n};
}

std::optional<RayHit> to_hit(const Best& best, const std::vector<Box>& statics, std::span<const Box> dynamics) {
  if (best.key == kNoKey) return std::nullopt;
  RayHit hit;
  hit.range_m = best.t;
  if (best.key == kFloorKey) {
    hit.label = SurfaceLabel::kFloor;
    hit.box_index = -1;
  } else if (best.key < statics.size()) {
    hit.box_index = static_cast<int>(best.key);
    hit.label = statics[best.key].label;
  } else {
    const std::size_t j = static_cast<std::size_t>(best.key) - statics.size();
    hit.box_index = static_cast<int>(j);
    hit.label = dynamics[j].label;
    hit.dynamic = true;
  }
  return hit;
}

std::uint64_t key_of(const std::optional<RayHit>& hit, std::size_t static_count) {
  if (!hit) return kNoKey;
  if (hit->box_index < 0) return kFloorKey;
  const auto i = static_cast<std::uint64_t>(hit->box_index);
  return hit->dynamic ? static_count + i : i;
}

}  // namespace

Raycaster::Raycaster(std::vector<Box> static_boxes, bool with_floor)
    : boxes_(std::move(static_boxes)), with_floor_(with_floor) {
  if (boxes_.empty()) return;
  std::vector<BuildItem> items;
  items.reserve(boxes_.size());
  for (std::size_t i = 0; i < boxes_.size(); ++i) items.push_back(world_bounds(boxes_[i], static_cast<std::int32_t>(i)));
  nodes_.reserve(2 * boxes_.size());
  Builder(items, nodes_).build(0, items.size(), 0);
  nodes_.shrink_to_fit();
  packed_.reserve(items.size());
  for (const BuildItem& item : items) packed_.push_back(pack(boxes_[static_cast<std::size_t>(item.index)], item.index));
}

std::size_t Raycaster::node_count() const { return nodes_.size(); }

Raycaster::~Raycaster() = default;
Raycaster::Raycaster(const Raycaster&) = default;
Raycaster::Raycaster(Raycaster&&) noexcept = default;
Raycaster& Raycaster::operator=(const Raycaster&) = default;
Raycaster& Raycaster::operator=(Raycaster&&) noexcept = default;

std::optional<RayHit> Raycaster::cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                      double min_range_m, double max_range_m,
                                      std::span<const Box> dynamic_boxes) const {
  const double lower = std::max(min_range_m, 0.0);
  if (!(max_range_m > lower)) return std::nullopt;
  const Ray r = make_ray(origin_m, direction);
  Best best{max_range_m, kNoKey};
  if (with_floor_) offer_floor(r, lower, best);
  // Dynamic boxes: a cheap test against a yaw-independent bound first, the cosine and sine only for
  // boxes the ray may meet.
  for (std::size_t j = 0; j < dynamic_boxes.size(); ++j) {
    const Box& box = dynamic_boxes[j];
    const double rxy = std::hypot(box.half_size_m.x(), box.half_size_m.y());
    const double e[3] = {rxy, rxy, std::abs(box.half_size_m.z())};
    Node bound{};
    for (int a = 0; a < 3; ++a) {
      const double m = box.center_m[a];
      bound.bounds[a] = m - e[a] - (1e-9 + 1e-9 * std::abs(m - e[a]));
      bound.bounds[a + 3] = m + e[a] + (1e-9 + 1e-9 * std::abs(m + e[a]));
    }
    double t_near = 0.0;
    if (!node_hit(bound, r, lower, best.t, t_near)) continue;
    test_box(pack(box, static_cast<std::int32_t>(j)), boxes_.size() + j, r, lower, best);
  }
  if (!nodes_.empty()) traverse(nodes_, packed_, r, lower, best);
  return to_hit(best, boxes_, dynamic_boxes);
}

void Raycaster::cast_many(const Eigen::Vector3d& origin_m, std::span<const Eigen::Vector3d> directions,
                          double min_range_m, double max_range_m, std::span<std::optional<RayHit>> hits,
                          std::span<const Box> dynamic_boxes) const {
  const std::size_t n = std::min(directions.size(), hits.size());
  const double lower = std::max(min_range_m, 0.0);
  if (!(max_range_m > lower)) {
    for (std::size_t i = 0; i < n; ++i) hits[i].reset();
    return;
  }
  // Up to one chunk of dynamic boxes is packed once and tested before the hierarchy (its hits
  // then bound the traversal); more are added chunk by chunk afterwards.
  std::array<PackedBox, kDynamicChunk> chunk;
  const bool one_chunk = dynamic_boxes.size() <= kDynamicChunk;
  const std::span<const PackedBox> first =
      one_chunk ? pack_chunk(dynamic_boxes, 0, chunk) : std::span<const PackedBox>{};
  for (std::size_t i = 0; i < n; ++i) {
    const Ray r = make_ray(origin_m, directions[i]);
    Best best{max_range_m, kNoKey};
    if (with_floor_) offer_floor(r, lower, best);
    offer_dynamic(first, boxes_.size(), r, lower, best);
    if (!nodes_.empty()) traverse(nodes_, packed_, r, lower, best);
    hits[i] = to_hit(best, boxes_, dynamic_boxes);
  }
  if (one_chunk) return;
  for (std::size_t begin = 0; begin < dynamic_boxes.size(); begin += kDynamicChunk) {
    const std::span<const PackedBox> packed = pack_chunk(dynamic_boxes, begin, chunk);
    for (std::size_t i = 0; i < n; ++i) {
      const Ray r = make_ray(origin_m, directions[i]);
      Best best{hits[i] ? hits[i]->range_m : max_range_m, key_of(hits[i], boxes_.size())};
      const std::uint64_t before = best.key;
      offer_dynamic(packed, boxes_.size(), r, lower, best);
      if (best.key != before) hits[i] = to_hit(best, boxes_, dynamic_boxes);
    }
  }
}

std::optional<double> intersect_box(const Box& box, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                    double max_range_m) {
  const PackedBox b = pack(box, 0);
  const Ray r = make_ray(origin_m, direction);
  double t0 = 0.0;
  double t1 = 0.0;
  if (!box_interval(b, r, t0, t1)) return std::nullopt;
  const double t = t0 > 0.0 ? t0 : t1;
  if (t > 0.0 && t <= max_range_m) return t;
  return std::nullopt;
}

}  // namespace semmap::sim
