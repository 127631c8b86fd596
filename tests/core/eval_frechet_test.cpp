// The Fréchet distance against moments worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/frechet.h"

using namespace mofa;

namespace {

// Four points on the axes: mean 0, covariance 2/3 I.
std::vector<float> cross(float scale, float dx, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  std::vector<float> out;
  for (auto [x, y] : {std::pair{-1.f, 0.f}, {1.f, 0.f}, {0.f, -1.f}, {0.f, 1.f}}) {
    const float px = scale * x + dx, py = scale * y;
    out.push_back(c * px - s * py);
    out.push_back(s * px + c * py);
  }
  return out;
}

TEST(EvalFrechet, MomentsOfAKnownSet) {
  const FeatureMoments m = feature_moments(cross(1, 0, 0), 2);
  EXPECT_EQ(m.count, 4);
  EXPECT_NEAR(m.mean[0], 0.0, 1e-12);
  EXPECT_NEAR(m.cov[0], 2.0 / 3, 1e-9);
  EXPECT_NEAR(m.cov[1], 0.0, 1e-9);
  EXPECT_NEAR(m.cov[3], 2.0 / 3, 1e-9);
}

TEST(EvalFrechet, DistanceOfShiftedAndScaledSets) {
  const FeatureMoments a = feature_moments(cross(1, 0, 0), 2);
  EXPECT_NEAR(frechet_distance(a, a), 0.0, 1e-9);
  // Mean 3 apart, std doubled: 9 + 2 * (sqrt(8/3) - sqrt(2/3))^2 = 9 + 4/3.
  const FeatureMoments b = feature_moments(cross(2, 3, 0), 2);
  EXPECT_NEAR(frechet_distance(a, b), 9.0 + 4.0 / 3, 1e-6);
  EXPECT_NEAR(frechet_distance(b, a), 9.0 + 4.0 / 3, 1e-6);
  // Turning both sets the same way changes nothing (full covariances now).
  EXPECT_NEAR(frechet_distance(feature_moments(cross(1, 0, 0.5f), 2), feature_moments(cross(2, 3, 0.5f), 2)),
              9.0 + 4.0 / 3, 1e-5);
}

TEST(EvalFrechet, EigenvaluesOfASymmetricMatrix) {
  // [[2,1],[1,2]] has eigenvalues 1 and 3.
  std::vector<double> values, vectors;
  symmetric_eigen({2, 1, 1, 2}, 2, &values, &vectors);
  std::sort(values.begin(), values.end());
  EXPECT_NEAR(values[0], 1.0, 1e-12);
  EXPECT_NEAR(values[1], 3.0, 1e-12);
  EXPECT_NEAR(std::abs(vectors[0]), std::sqrt(0.5), 1e-9);
}

}  // namespace
