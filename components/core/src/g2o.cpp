#include "semmap/core/g2o.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits on whitespace into a reused vector: the parser is line-bound, and a stream per line or
// token is several times slower on the large datasets.
void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t begin = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    fields.push_back(line.substr(begin, i - begin));
  }
}

// Field names per element, tag first, for the messages.
const std::vector<std::string>& names_se2_vertex() {
  static const std::vector<std::string> n = {"VERTEX_SE2", "id", "x", "y", "theta"};
  return n;
}
const std::vector<std::string>& names_se2_edge() {
  static const std::vector<std::string> n = {"EDGE_SE2", "i", "j", "dx", "dy", "dtheta", "I11", "I12", "I13", "I22",
                                             "I23", "I33"};
  return n;
}
const std::vector<std::string>& names_se3_vertex() {
  static const std::vector<std::string> n = {"VERTEX_SE3:QUAT", "id", "x", "y", "z", "qx", "qy", "qz", "qw"};
  return n;
}
const std::vector<std::string>& names_se3_edge() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v = {"EDGE_SE3:QUAT", "i", "j", "dx", "dy", "dz", "dqx", "dqy", "dqz", "dqw"};
    for (int r = 1; r <= 6; ++r)
      for (int c = r; c <= 6; ++c) v.push_back("I" + std::to_string(r) + std::to_string(c));
    return v;
  }();
  return n;
}

std::string quoted(std::string_view token) {
  // Mangled input can hold one huge token; the message only needs to identify it.
  if (token.size() > 40) return "'" + std::string(token.substr(0, 40)) + "...'";
  return "'" + std::string(token) + "'";
}

class LineParser {
 public:
  LineParser(const std::string& file, std::size_t line_no, const std::vector<std::string_view>& fields)
      : file_(file), line_no_(line_no), fields_(fields) {}

  [[noreturn]] void fail(const std::string& reason) const { throw ParseError(file_, line_no_, reason); }

  void expect_count(const std::vector<std::string>& names) const {
    if (fields_.size() == names.size()) return;
    std::string list;
    for (std::size_t k = 1; k < names.size(); ++k) list += (k > 1 ? " " : "") + names[k];
    if (names.size() > 12) list = names[1] + " " + names[2] + " ... " + names.back();
    fail(names[0] + " expects " + std::to_string(names.size() - 1) + " values (" + list + "), got " +
         std::to_string(fields_.size() - 1));
  }

  int id(std::size_t k, const std::string& name) const {
    const std::string_view token = fields_[k];
    int value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) {
      fail(name + " is not an integer vertex id: " + quoted(token));
    }
    if (value < 0) fail(name + " is a negative vertex id: " + std::to_string(value));
    return value;
  }

  double number(std::size_t k, const std::string& name) const {
    const std::string_view token = fields_[k];
    double value = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec == std::errc::result_out_of_range) fail(name + " is out of the range of a double: " + quoted(token));
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
      fail(name + " is not a finite number: " + quoted(token));
    }
    return value;
  }

  // The pose from field `first` on: x y theta (2D: a rotation about z) or x y z qx qy qz qw.
  Eigen::Isometry3d pose(std::size_t first, const std::vector<std::string>& names, bool se2) const {
    double v[7] = {};
    for (std::size_t k = 0; k < (se2 ? 3u : 7u); ++k) v[k] = number(first + k, names[first + k]);  // the first bad one
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (se2) {
      T.linear() = Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T.translation() = Eigen::Vector3d(v[0], v[1], 0.0);
      return T;
    }
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // Eigen takes w first
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= 1e-3)) {
      char reason[96];
      std::snprintf(reason, sizeof(reason), "quaternion is not of unit length (|q| = %.6f)", norm);
      fail(reason);
    }
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }

  // The upper triangle, row-major, mirrored: the file cannot state an asymmetric matrix. An
  // indefinite matrix whose translation and rotation blocks are each positive semi-definite (SE-Sync's
  // cubicle) is read as SE-Sync reads it: the blocks kept, the cross terms between them set to 0;
  // *cross_dropped says so. A PSD matrix is kept exactly as written.
  template <int N>
  Eigen::Matrix<double, N, N> information(std::size_t first, const std::vector<std::string>& names,
                                          bool* cross_dropped) const {
    Eigen::Matrix<double, N, N> info;
    std::size_t k = first;
    for (int r = 0; r < N; ++r) {
      for (int c = r; c < N; ++c, ++k) {
        info(r, c) = info(c, r) = number(k, names[k]);
        if (std::abs(info(r, c)) > kG2oMaxInformation) {
          fail(names[k] + " = " + std::string(fields_[k]) + " is beyond the information limit of 1e150 (its products " +
               "overflow: an optimiser would compute inf poses)");
        }
      }
    }
    for (int r = 0; r < N; ++r) {
      if (info(r, r) < 0.0) {
        fail("information matrix has a negative diagonal entry: I" + std::to_string(r + 1) + std::to_string(r + 1) +
             " = " + std::string(fields_[first + static_cast<std::size_t>(r * N - r * (r - 1) / 2)]));
      }
    }
    *cross_dropped = false;
    const std::optional<double> whole = negative_eigenvalue<N>(info);
    if (!whole) return info;
    // SE2: translation (x, y) and theta; SE3: translation (x, y, z) and rotation (qx, qy, qz).
    constexpr int kTranslation = N == 3 ? 2 : 3;
    constexpr int kRotation = N - kTranslation;
    const char* const translation_names = N == 3 ? "I11 I12 I22" : "I11 .. I33";
    const char* const rotation_names = N == 3 ? "I33" : "I44 .. I66";
    if (const auto t = negative_eigenvalue<kTranslation>(info.template topLeftCorner<kTranslation, kTranslation>())) {
      fail_indefinite(*whole, "its translation block (" + std::string(translation_names) + ")", *t);
    }
    if (const auto r = negative_eigenvalue<kRotation>(info.template bottomRightCorner<kRotation, kRotation>())) {
      fail_indefinite(*whole, "its rotation block (" + std::string(rotation_names) + ")", *r);
    }
    info.template topRightCorner<kTranslation, kRotation>().setZero();
    info.template bottomLeftCorner<kRotation, kTranslation>().setZero();
    *cross_dropped = true;
    return info;
  }

 private:
  [[noreturn]] void fail_indefinite(double whole, const std::string& block, double block_eigenvalue) const {
    char reason[192];
    std::snprintf(reason, sizeof(reason),
                  "information matrix is not positive semi-definite (smallest eigenvalue %g), nor is %s (smallest "
                  "eigenvalue %g)",
                  whole, block.c_str(), block_eigenvalue);
    fail(reason);
  }

  // The smallest eigenvalue when the matrix is not positive semi-definite, else nullopt.
  template <int M>
  static std::optional<double> negative_eigenvalue(const Eigen::Matrix<double, M, M>& info) {
    // Scaled to entries in [-1, 1] so that huge values cannot overflow the factorisations.
    const double scale = info.cwiseAbs().maxCoeff();
    if (scale == 0.0) return std::nullopt;
    const Eigen::Matrix<double, M, M> unit = info / scale;
    if (Eigen::LLT<Eigen::Matrix<double, M, M>>(unit).info() == Eigen::Success) return std::nullopt;  // definite: the usual case
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, M, M>> eig(unit, Eigen::EigenvaluesOnly);
    const double smallest = eig.eigenvalues().minCoeff();
    // Datasets print ~6 significant digits, so a singular matrix may come out a little negative.
    if (smallest >= -1e-6 * eig.eigenvalues().cwiseAbs().maxCoeff()) return std::nullopt;
    return smallest * scale;
  }

  const std::string& file_;
  std::size_t line_no_;
  const std::vector<std::string_view>& fields_;
};

struct VertexSeen {
  PoseGraph::Vertex vertex;
  std::size_t line_no = 0;  // of its VERTEX line, 0 when only edges name it
};

}  // namespace

const PoseGraph::Vertex* PoseGraph::find(int id) const {
  const auto it = std::lower_bound(vertices.begin(), vertices.end(), id,
                                   [](const Vertex& v, int wanted) { return v.id < wanted; });
  return it != vertices.end() && it->id == id ? &*it : nullptr;
}

PoseGraph parse_g2o(const std::string& text, const std::string& file, const ResourceLimits& limits) {
  PoseGraph graph;
  std::unordered_map<int, VertexSeen> seen;
  std::vector<std::pair<int, std::size_t>> fixes;  // id, line
  std::size_t kind_line = 0;                       // of the first element, which sets the kind
  std::string kind_tag;
  std::size_t cross_dropped_edges = 0, cross_dropped_first_line = 0;  // for the one warning of the file

  std::vector<std::string_view> fields;
  std::size_t line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;

    split(line, fields);
    if (fields.empty() || fields[0][0] == '#') continue;
    const LineParser p(file, line_no, fields);
    const std::string_view tag = fields[0];
    if (seen.size() + graph.edges.size() + fixes.size() >= limits.max_elements) {
      p.fail("more than the limit max_elements = " + std::to_string(limits.max_elements) + " vertices, edges and fixes");
    }

    if (tag == "FIX") {
      if (fields.size() < 2) p.fail("FIX expects at least 1 vertex id, got 0");
      for (std::size_t k = 1; k < fields.size(); ++k) fixes.emplace_back(p.id(k, "id"), line_no);
      continue;
    }

    const bool se2 = tag == "VERTEX_SE2" || tag == "EDGE_SE2";
    const bool se3 = tag == "VERTEX_SE3:QUAT" || tag == "EDGE_SE3:QUAT";
    if (!se2 && !se3) {
      p.fail("unsupported element " + quoted(tag) +
             " (only VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT and FIX are read)");
    }
    const PoseGraph::Kind kind = se2 ? PoseGraph::Kind::kSE2 : PoseGraph::Kind::kSE3;
    if (kind_line == 0) {
      kind_line = line_no;
      kind_tag = std::string(tag);
      graph.kind = kind;
    } else if (kind != graph.kind) {
      p.fail(std::string(tag) + " in a " + (se2 ? "3D" : "2D") + " graph (line " + std::to_string(kind_line) +
             " is " + kind_tag + "): a file must be all-2D or all-3D");
    }

    if (tag == "VERTEX_SE2" || tag == "VERTEX_SE3:QUAT") {
      const auto& names = se2 ? names_se2_vertex() : names_se3_vertex();
      p.expect_count(names);
      VertexSeen v;
      v.vertex.id = p.id(1, "id");
      v.line_no = line_no;
      v.vertex.T_world_vertex = p.pose(2, names, se2);
      const auto [it, inserted] = seen.try_emplace(v.vertex.id, v);
      if (!inserted && it->second.line_no > 0) {
        p.fail("duplicate vertex id " + std::to_string(v.vertex.id) + " (first defined on line " +
               std::to_string(it->second.line_no) + ")");
      }
      if (!inserted) it->second = v;  // an earlier edge named it before its VERTEX line
      continue;
    }

    // An edge.
    const auto& names = se2 ? names_se2_edge() : names_se3_edge();
    p.expect_count(names);
    PoseGraph::Edge edge;
    edge.from = p.id(1, "i");
    edge.to = p.id(2, "j");
    if (edge.from == edge.to) p.fail("edge connects vertex " + std::to_string(edge.from) + " to itself");
    edge.T_from_to = p.pose(3, names, se2);
    bool cross_dropped = false;
    if (se2) {
      edge.information = p.information<3>(6, names, &cross_dropped);
    } else {
      edge.information = p.information<6>(10, names, &cross_dropped);
    }
    if (cross_dropped && cross_dropped_edges++ == 0) cross_dropped_first_line = line_no;
    for (const int id : {edge.from, edge.to}) {
      if (seen.find(id) == seen.end()) {
        VertexSeen v;
        v.vertex.id = id;
        v.vertex.has_estimate = false;
        seen.emplace(id, v);
      }
    }
    graph.edges.push_back(std::move(edge));
  }

  if (kind_line == 0) throw ParseError(file, 0, "no VERTEX or EDGE element");
  for (const auto& [id, fix_line] : fixes) {
    const auto it = seen.find(id);
    if (it == seen.end()) {
      throw ParseError(file, fix_line, "FIX of vertex " + std::to_string(id) + ", which no vertex or edge names");
    }
    it->second.vertex.fixed = true;
  }
  if (cross_dropped_edges > 0) {
    const bool planar = graph.kind == PoseGraph::Kind::kSE2;
    graph.edges_with_cross_information_dropped = cross_dropped_edges;
    graph.warnings.push_back(
        file + ":" + std::to_string(cross_dropped_first_line) + ": " + std::to_string(cross_dropped_edges) + " of " +
        std::to_string(graph.edges.size()) + " edges (the first on this line) have an information matrix that is " +
        "not positive semi-definite while its translation and rotation blocks are; read as SE-Sync reads them: " +
        "those blocks kept, the translation-rotation cross terms (" + (planar ? "I13 I23" : "I14 .. I36") +
        ") dropped (set to 0)");
  }
  graph.vertices.reserve(seen.size());
  for (const auto& entry : seen) graph.vertices.push_back(entry.second.vertex);
  std::sort(graph.vertices.begin(), graph.vertices.end(),
            [](const PoseGraph::Vertex& a, const PoseGraph::Vertex& b) { return a.id < b.id; });
  return graph;
}

PoseGraph read_g2o(const std::string& path, const ResourceLimits& limits) {
  return parse_g2o(read_bounded_file(path, limits), path, limits);
}

namespace {

void append(std::string& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), " %.17g", value);
  out += buffer;
}

void append_upper_triangle(std::string& out, const Eigen::MatrixXd& information) {
  for (Eigen::Index r = 0; r < information.rows(); ++r)
    for (Eigen::Index c = r; c < information.cols(); ++c) append(out, information(r, c));
}

// 2D needs a pose with no z and a rotation about z only; 1e-9 forgives round-off from composing.
bool is_planar(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return std::abs(T.translation().z()) <= 1e-9 && std::abs(R(2, 0)) <= 1e-9 && std::abs(R(2, 1)) <= 1e-9 &&
         std::abs(R(0, 2)) <= 1e-9 && std::abs(R(1, 2)) <= 1e-9 && std::abs(R(2, 2) - 1.0) <= 1e-9;
}

void append_pose(std::string& out, PoseGraph::Kind kind, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d t = T.translation();
  if (kind == PoseGraph::Kind::kSE2) {
    append(out, t.x());
    append(out, t.y());
    append(out, std::atan2(T.linear()(1, 0), T.linear()(0, 0)));
    return;
  }
  const Eigen::Quaterniond q(T.linear());
  for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) append(out, v);
}

}  // namespace

void write_g2o(const std::string& path, const PoseGraph& graph) {
  const bool se2 = graph.kind == PoseGraph::Kind::kSE2;
  const Eigen::Index n = se2 ? 3 : 6;
  auto refuse = [&path](const std::string& why) {
    throw std::invalid_argument(path + ": cannot write as g2o: " + why);
  };
  if (graph.vertices.empty() && graph.edges.empty()) refuse("the graph has no vertex or edge");

  std::vector<const PoseGraph::Vertex*> vertices;
  for (const PoseGraph::Vertex& v : graph.vertices) vertices.push_back(&v);
  std::sort(vertices.begin(), vertices.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  std::vector<int> vertex_ids, edge_ids;  // sorted, to look up
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const PoseGraph::Vertex& v = *vertices[k];
    if (v.id < 0 || (k > 0 && vertices[k - 1]->id == v.id)) {
      refuse("vertex id " + std::to_string(v.id) + " is negative or repeated");
    }
    if (v.has_estimate && !v.T_world_vertex.matrix().allFinite()) {
      refuse("vertex " + std::to_string(v.id) + " has a pose that is not finite (the reader would refuse it)");
    }
    if (se2 && v.has_estimate && !is_planar(v.T_world_vertex)) {
      refuse("vertex " + std::to_string(v.id) + " is not planar in a 2D graph");
    }
    vertex_ids.push_back(v.id);
  }
  for (const PoseGraph::Edge& e : graph.edges) {
    const std::string name = "edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
    if (e.from == e.to) refuse(name + " connects a vertex to itself");
    for (const int id : {e.from, e.to}) {
      // Reading would invent the missing vertex, so the graph would not come back as it was.
      if (!std::binary_search(vertex_ids.begin(), vertex_ids.end(), id)) refuse(name + " names no vertex of the graph");
      edge_ids.push_back(id);
    }
    if (e.information.rows() != n || e.information.cols() != n) {
      refuse(name + " has a " + std::to_string(e.information.rows()) + "x" + std::to_string(e.information.cols()) +
             " information matrix, expected " + std::to_string(n) + "x" + std::to_string(n));
    }
    if (!e.T_from_to.matrix().allFinite() || !e.information.allFinite()) {
      refuse(name + " has a measurement or information entry that is not finite (the reader would refuse it)");
    }
    if (se2 && !is_planar(e.T_from_to)) refuse(name + " is not planar in a 2D graph");
  }
  std::sort(edge_ids.begin(), edge_ids.end());
  for (const PoseGraph::Vertex* v : vertices) {
    if (!v->has_estimate && !std::binary_search(edge_ids.begin(), edge_ids.end(), v->id)) {
      refuse("vertex " + std::to_string(v->id) + " has no estimate and no edge, so no line can state it");
    }
  }

  std::string out = se2 ? "# 2D pose graph (m, rad; written by semmap)\n"
                        : "# 3D pose graph (m, unit quaternion qx qy qz qw; written by semmap)\n";
  const char* vertex_tag = se2 ? "VERTEX_SE2 " : "VERTEX_SE3:QUAT ";
  const char* edge_tag = se2 ? "EDGE_SE2 " : "EDGE_SE3:QUAT ";
  for (const PoseGraph::Vertex* v : vertices) {
    if (!v->has_estimate) continue;
    out += vertex_tag + std::to_string(v->id);
    append_pose(out, graph.kind, v->T_world_vertex);
    out += '\n';
  }
  for (const PoseGraph::Vertex* v : vertices) {
    if (v->fixed) out += "FIX " + std::to_string(v->id) + "\n";
  }
  for (const PoseGraph::Edge& e : graph.edges) {
    out += edge_tag + std::to_string(e.from) + " " + std::to_string(e.to);
    append_pose(out, graph.kind, e.T_from_to);
    append_upper_triangle(out, e.information);
    out += '\n';
  }

  std::ofstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << out;
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
