// Polygonises the zero level set of a signed distance (negative inside) by
// naive surface nets: one vertex per grid cell the surface crosses, at the
// mean of its edge crossings, then moved onto the surface along the
// gradient; a quad across every crossed grid edge. No tables, watertight
// where the surface stays inside the grid, smooth normals from the field.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "math/rotation.h"

namespace mofa {

struct TriangleMesh {
  std::vector<Vec3> positions, normals;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

// `distance` sampled every `cell` units over [lo, hi] (the surface must lie
// strictly inside).
TriangleMesh surface_nets(const std::function<float(const Vec3&)>& distance, const Vec3& lo, const Vec3& hi,
                          float cell);

}  // namespace mofa
