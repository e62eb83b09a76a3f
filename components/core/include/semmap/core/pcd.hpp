#pragma once
// PCD files (PCL's point cloud format, version 0.7): DATA ascii, binary and binary_compressed.
// Reads the x, y, z fields (float32 or float64) and intensity when present; other fields are
// skipped. Points are kept as stored, NaN included (unorganised "dense false" clouds keep them).

#include <string>
#include <string_view>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap {

// read_pcd maps the file into memory and parses it in place.
// Throws ParseError naming the file (and the header line) for anything malformed: unknown DATA
// kind, missing x/y/z, sizes that do not match, a TYPE F field of SIZE other than 4 or 8,
// truncated data; before allocating, more points than limits.max_cloud_points or than the data can
// hold, and a binary_compressed size above limits.max_decompressed_bytes or beyond what LZF can
// expand its compressed bytes to.
PointCloud read_pcd(const std::string& path, const ResourceLimits& limits = default_resource_limits());
PointCloud parse_pcd(std::string_view bytes, const std::string& name_for_errors,
                     const ResourceLimits& limits = default_resource_limits());

// Writes DATA binary with fields x y z [intensity] and the sensor origin as VIEWPOINT.
// Throws std::runtime_error naming the file when it cannot be written.
void write_pcd(const std::string& path, const PointCloud& cloud);

}  // namespace semmap
