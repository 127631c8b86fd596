// Shared by the BVH tests: the fixture corpora and small readers.
#pragma once

#include <dirent.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bvh/bvh.h"

namespace mofa::bvh_fixture {

inline constexpr float kDeg = 3.14159265358979f / 180.0f;
inline const std::string kGood = std::string(MOFA_TEST_DATA) + "/bvh_good/";
inline const std::string kBad = std::string(MOFA_TEST_DATA) + "/bvh_bad/";

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::vector<std::string> bvh_files(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.compare(n.size() - 4, 4, ".bvh") == 0) out.push_back(n);
    }
    closedir(d);
  }
  return out;
}

inline BvhDocument read_doc(const std::string& path) {
  BvhDocument doc;
  std::string error;
  EXPECT_TRUE(read_bvh_file(path, &doc, &error)) << error;
  return doc;
}

inline Clip load(const std::string& path, bool collapse = true) {
  Clip clip;
  std::string error;
  BvhBuildOptions options;
  options.collapse_static_root = collapse;
  EXPECT_TRUE(load_bvh_clip(path, &clip, &error, options)) << error;
  return clip;
}

inline Quat axis(int a, float degrees) {
  Vec3 v(0.0f);
  v[a] = 1.0f;
  return quat_from_axis_angle(v, degrees * kDeg);
}
inline constexpr int X = 0, Y = 1, Z = 2;

inline void expect_near(const Vec3& a, const Vec3& b, float tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << what << " component " << i;
}

}  // namespace mofa::bvh_fixture
