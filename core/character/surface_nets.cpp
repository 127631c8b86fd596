#include "character/surface_nets.h"

#include <array>
#include <cmath>

namespace mofa {

TriangleMesh surface_nets(const std::function<float(const Vec3&)>& distance, const Vec3& lo, const Vec3& hi,
                          float cell) {
  const int nx = static_cast<int>(std::ceil((hi.x - lo.x) / cell)) + 1,
            ny = static_cast<int>(std::ceil((hi.y - lo.y) / cell)) + 1,
            nz = static_cast<int>(std::ceil((hi.z - lo.z) / cell)) + 1;
  auto at = [&](int i, int j, int k) { return lo + cell * Vec3(i, j, k); };
  auto index = [&](int i, int j, int k) { return (static_cast<size_t>(k) * ny + j) * nx + i; };
  std::vector<float> d(static_cast<size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) d[index(i, j, k)] = distance(at(i, j, k));

  auto gradient = [&](const Vec3& p) {
    const float e = 0.25f * cell;
    const Vec3 g(distance(p + Vec3(e, 0, 0)) - distance(p - Vec3(e, 0, 0)),
                 distance(p + Vec3(0, e, 0)) - distance(p - Vec3(0, e, 0)),
                 distance(p + Vec3(0, 0, e)) - distance(p - Vec3(0, 0, e)));
    const float len = glm::length(g);
    return len > 0.0f ? g / len : Vec3(0, 1, 0);
  };

  // One vertex per crossed cell (cell (i,j,k) spans corners i..i+1, ...).
  TriangleMesh mesh;
  std::vector<int32_t> vertex_of(static_cast<size_t>(nx) * ny * nz, -1);
  static const int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                    {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        std::array<float, 8> c;
        for (int n = 0; n < 8; ++n) c[n] = d[index(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1))];
        Vec3 sum(0.0f);
        int crossings = 0;
        for (const auto& e : kEdges) {
          const float a = c[e[0]], b = c[e[1]];
          if ((a < 0.0f) == (b < 0.0f)) continue;
          const float t = a / (a - b);
          const Vec3 pa(e[0] & 1, (e[0] >> 1) & 1, (e[0] >> 2) & 1), pb(e[1] & 1, (e[1] >> 1) & 1, (e[1] >> 2) & 1);
          sum += pa + t * (pb - pa);
          ++crossings;
        }
        if (!crossings) continue;
        Vec3 p = at(i, j, k) + cell * (sum / static_cast<float>(crossings));
        // Two Newton steps onto the surface, kept inside the cell's reach.
        for (int step = 0; step < 2; ++step) {
          const float dist = distance(p);
          p -= std::fmax(-cell, std::fmin(cell, dist)) * gradient(p);
        }
        vertex_of[index(i, j, k)] = static_cast<int32_t>(mesh.positions.size());
        mesh.positions.push_back(p);
        mesh.normals.push_back(gradient(p));
      }

  // A quad across each crossed grid edge, joining the four cells around it,
  // wound so that its normal points from inside (negative) to outside.
  auto quad = [&](size_t a, size_t b, size_t c, size_t e, bool flip) {
    const int32_t v[4] = {vertex_of[a], vertex_of[b], vertex_of[c], vertex_of[e]};
    if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[3] < 0) return;
    const uint32_t q[4] = {static_cast<uint32_t>(v[0]), static_cast<uint32_t>(v[1]), static_cast<uint32_t>(v[2]),
                           static_cast<uint32_t>(v[3])};
    if (flip)
      mesh.indices.insert(mesh.indices.end(), {q[0], q[2], q[1], q[0], q[3], q[2]});
    else
      mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  };
  for (int k = 1; k + 1 < nz; ++k)
    for (int j = 1; j + 1 < ny; ++j)
      for (int i = 1; i + 1 < nx; ++i) {
        const bool inside = d[index(i, j, k)] < 0.0f;
        // Edge along +x from (i,j,k): cells (i, j-1..j, k-1..k).
        if (inside != (d[index(i + 1, j, k)] < 0.0f))
          quad(index(i, j - 1, k - 1), index(i, j, k - 1), index(i, j, k), index(i, j - 1, k), !inside);
        if (inside != (d[index(i, j + 1, k)] < 0.0f))
          quad(index(i - 1, j, k - 1), index(i - 1, j, k), index(i, j, k), index(i, j, k - 1), !inside);
        if (inside != (d[index(i, j, k + 1)] < 0.0f))
          quad(index(i - 1, j - 1, k), index(i, j - 1, k), index(i, j, k), index(i - 1, j, k), !inside);
      }
  return mesh;
}

}  // namespace mofa
