// Fréchet distance between two sets of feature vectors, each summarised by
// its mean and covariance (the FID formula):
//   |mu_a - mu_b|^2 + tr(S_a + S_b - 2 (S_a^1/2 S_b S_a^1/2)^1/2)
// No LibTorch: a Jacobi eigensolver in double precision is plenty for the
// 256-d features of the motion encoder.
#pragma once

#include <vector>

namespace mofa {

struct FeatureMoments {
  int dim = 0, count = 0;
  std::vector<double> mean;  // dim
  std::vector<double> cov;   // dim x dim, row-major, divided by count - 1 (by 1 for a single row)
};

// rows x dim floats, row-major; rows >= 1.
FeatureMoments feature_moments(const std::vector<float>& rows, int dim);

double frechet_distance(const FeatureMoments& a, const FeatureMoments& b);

// Eigenvalues (and, column k of *vectors, eigenvectors) of a symmetric n x n
// row-major matrix, by cyclic Jacobi rotations.
void symmetric_eigen(std::vector<double> matrix, int n, std::vector<double>* values,
                     std::vector<double>* vectors);

}  // namespace mofa
