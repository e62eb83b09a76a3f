#pragma once
// PCD files (PCL's point cloud format, version 0.7): DATA ascii, binary and binary_compressed.
// Reads the x, y, z fields (float32 or float64) and intensity when present; other fields are
// skipped. Points are kept as stored, NaN included (unorganised "dense false" clouds keep them).

#include <string>
#include <string_view>

#include "semmap/core/point_cloud.hpp"

namespace semmap {

// read_pcd maps the file into memory and parses it in place.
// Throws ParseError naming the file (and the header line) for anything malformed: unknown DATA
// kind, missing x/y/z, sizes that do not match, truncated data.
PointCloud read_pcd(const std::string& path);
PointCloud parse_pcd(std::string_view bytes, const std::string& name_for_errors);

// Writes DATA binary with fields x y z [intensity] and the sensor origin as VIEWPOINT.
// Throws std::runtime_error naming the file when it cannot be written.
void write_pcd(const std::string& path, const PointCloud& cloud);

}  // namespace semmap
