#pragma once
// g2o pose graphs in text form, as in the SE-Sync / g2o benchmark datasets:
//   VERTEX_SE2 id x y theta                                  (m, rad)
//   EDGE_SE2 i j dx dy dtheta I11 I12 I13 I22 I23 I33        (information upper triangle, row-major)
//   VERTEX_SE3:QUAT id x y z qx qy qz qw                      (m, unit quaternion)
//   EDGE_SE3:QUAT i j dx dy dz dqx dqy dqz dqw I11 I12 .. I66 (21 upper-triangle entries, row-major)
//   FIX id [id ...]
// Blank lines and lines starting with '#' are skipped; any other tag is rejected.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

struct PoseGraph {
  // A file is all-2D or all-3D. 2D poses are stored as 3D isometries: translation (x, y, 0) and a
  // rotation of theta about z, so that algorithms see one pose type.
  enum class Kind { kSE2, kSE3 };

  struct Vertex {
    int id = 0;
    Eigen::Isometry3d T_world_vertex = Eigen::Isometry3d::Identity();
    // False for a vertex named only by edges (no VERTEX line, e.g. manhattan.g2o): its pose is
    // the identity and means nothing.
    bool has_estimate = true;
    bool fixed = false;  // named by a FIX line
  };

  struct Edge {
    int from = 0;
    int to = 0;
    Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  // the measurement
    // Symmetric positive semi-definite. kSE2: 3x3 over (x, y, theta). kSE3: 6x6 over
    // (x, y, z, qx, qy, qz), g2o's quaternion-vector parameterisation, kept as in the file (but
    // see edges_with_cross_information_dropped).
    Eigen::MatrixXd information;
  };

  Kind kind = Kind::kSE2;
  std::vector<Vertex> vertices;  // sorted by id; ids are unique and non-negative
  std::vector<Edge> edges;       // in file order

  // What the reader changed to read the file: one message per kind of change, not per element,
  // "file:line: ..." with the first line concerned. The tools print them to stderr.
  std::vector<std::string> warnings;
  // Edges whose information matrix was indefinite while its translation block (x, y[, z]) and
  // rotation block (theta, or qx qy qz) were each positive semi-definite (SE-Sync's cubicle):
  // read as SE-Sync reads them, the two blocks kept and the cross terms between them set to 0.
  std::size_t edges_with_cross_information_dropped = 0;

  // The vertex with this id, or nullptr.
  const Vertex* find(int id) const;
};

// Throws ParseError with file and line for: an unsupported tag, a wrong number of fields, an id
// that is not a non-negative integer, a value that is not a finite number, a duplicate vertex id,
// an edge from a vertex to itself, a quaternion off unit length by more than 1e-3 (accepted ones
// are normalised), an information matrix that is not positive semi-definite and whose translation
// or rotation block is not either (one whose blocks are is read with a warning, see
// edges_with_cross_information_dropped), a FIX of an id no
// vertex or edge names, 2D and 3D elements in one file, or a file with no vertex or edge at all;
// an information entry of magnitude above kG2oMaxInformation (its products overflow a double:
// an optimiser would write inf poses); more vertices and edges than limits.max_elements. read_g2o
// also refuses a file that is not regular or is larger than limits.max_file_bytes.
inline constexpr double kG2oMaxInformation = 1e150;
PoseGraph parse_g2o(const std::string& text, const std::string& name_for_errors,
                    const ResourceLimits& limits = default_resource_limits());
PoseGraph read_g2o(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// Writes the same kind it is given, at full precision (%.17g), so reading it back reproduces the
// graph. Vertices without an estimate get no VERTEX line (as they were read). Throws
// std::invalid_argument for a graph the format cannot hold (no elements, a 2D graph with a
// non-planar pose, an information matrix of the wrong size, a vertex without estimate that no edge
// names, a number that is not finite: the reader would refuse it) and std::runtime_error when the
// file cannot be written.
void write_g2o(const std::string& path, const PoseGraph& graph);

}  // namespace semmap
