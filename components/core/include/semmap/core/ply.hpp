#pragma once
// PLY files (Stanford polygon format) holding point clouds: format ascii 1.0,
// binary_little_endian 1.0 and binary_big_endian 1.0. Reads the vertex element's x, y, z
// (float or double) and an intensity property when present (intensity, scalar_intensity or
// reflectance); other properties and other elements (faces, ...) are skipped.

#include <string>
#include <string_view>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap {

// read_ply maps the file into memory. Throws ParseError naming the file (and the header line)
// for anything malformed: a missing "ply" magic or format line, unknown property types, a vertex
// element without x/y/z, counts the data cannot hold, ascii rows with the wrong number of values;
// an element count above limits.max_cloud_points (vertex) or limits.max_elements (others), or
// more rows than the bytes after the header can hold, before any row is read.
PointCloud read_ply(const std::string& path, const ResourceLimits& limits = default_resource_limits());
PointCloud parse_ply(std::string_view bytes, const std::string& name_for_errors,
                     const ResourceLimits& limits = default_resource_limits());

// Writes binary_little_endian with float x y z [intensity].
void write_ply(const std::string& path, const PointCloud& cloud);

}  // namespace semmap
