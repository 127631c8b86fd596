#include "eval/frechet.h"

#include <algorithm>
#include <cmath>

namespace mofa {

FeatureMoments feature_moments(const std::vector<float>& rows, int dim) {
  FeatureMoments m;
  m.dim = dim;
  m.count = dim > 0 ? static_cast<int>(rows.size() / dim) : 0;
  m.mean.assign(dim, 0.0);
  m.cov.assign(static_cast<size_t>(dim) * dim, 0.0);
  if (m.count == 0) return m;
  for (int r = 0; r < m.count; ++r)
    for (int i = 0; i < dim; ++i) m.mean[i] += rows[static_cast<size_t>(r) * dim + i];
  for (double& v : m.mean) v /= m.count;
  std::vector<double> centred(dim);
  for (int r = 0; r < m.count; ++r) {
    for (int i = 0; i < dim; ++i) centred[i] = rows[static_cast<size_t>(r) * dim + i] - m.mean[i];
    for (int i = 0; i < dim; ++i) {
      double* row = &m.cov[static_cast<size_t>(i) * dim];
      for (int k = i; k < dim; ++k) row[k] += centred[i] * centred[k];
    }
  }
  const double denom = m.count > 1 ? m.count - 1.0 : 1.0;
  for (int i = 0; i < dim; ++i) {
    for (int k = i; k < dim; ++k) {
      const double v = m.cov[static_cast<size_t>(i) * dim + k] / denom;
      m.cov[static_cast<size_t>(i) * dim + k] = m.cov[static_cast<size_t>(k) * dim + i] = v;
    }
  }
  return m;
}

void symmetric_eigen(std::vector<double> a, int n, std::vector<double>* values,
                     std::vector<double>* vectors) {
  std::vector<double> v(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) v[static_cast<size_t>(i) * n + i] = 1.0;
  auto A = [&](int i, int k) -> double& { return a[static_cast<size_t>(i) * n + k]; };
  auto V = [&](int i, int k) -> double& { return v[static_cast<size_t>(i) * n + k]; };
  double total = 0.0;
  for (double x : a) total += x * x;
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0;
    for (int i = 0; i < n; ++i)
      for (int k = i + 1; k < n; ++k) off += A(i, k) * A(i, k);
    if (off <= 1e-30 * std::max(total, 1e-300)) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        if (A(p, q) == 0.0) continue;
        // The rotation that zeroes A(p, q) (Golub & Van Loan, algorithm 8.4.1).
        const double theta = (A(q, q) - A(p, p)) / (2.0 * A(p, q));
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < n; ++k) {
          const double akp = A(k, p), akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          const double apk = A(p, k), aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < n; ++k) {
          const double vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  values->resize(n);
  for (int i = 0; i < n; ++i) (*values)[i] = A(i, i);
  if (vectors) *vectors = std::move(v);
}

double frechet_distance(const FeatureMoments& a, const FeatureMoments& b) {
  const int n = a.dim;
  double mean_term = 0.0;
  for (int i = 0; i < n; ++i) mean_term += (a.mean[i] - b.mean[i]) * (a.mean[i] - b.mean[i]);
  // S_a^1/2 from S_a's eigenvectors (negative rounding noise clamped to 0).
  std::vector<double> values, vectors;
  symmetric_eigen(a.cov, n, &values, &vectors);
  std::vector<double> root(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      double sum = 0.0;
      for (int e = 0; e < n; ++e)
        sum += vectors[static_cast<size_t>(i) * n + e] * std::sqrt(std::max(values[e], 0.0)) *
               vectors[static_cast<size_t>(k) * n + e];
      root[static_cast<size_t>(i) * n + k] = sum;
    }
  }
  // M = S_a^1/2 S_b S_a^1/2 is symmetric positive semi-definite: tr(M^1/2) = sum sqrt(eig).
  std::vector<double> tmp(static_cast<size_t>(n) * n, 0.0), m(static_cast<size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int e = 0; e < n; ++e) {
      const double r = root[static_cast<size_t>(i) * n + e];
      for (int k = 0; k < n; ++k)
        tmp[static_cast<size_t>(i) * n + k] += r * b.cov[static_cast<size_t>(e) * n + k];
    }
  for (int i = 0; i < n; ++i)
    for (int e = 0; e < n; ++e) {
      const double t = tmp[static_cast<size_t>(i) * n + e];
      for (int k = 0; k < n; ++k)
        m[static_cast<size_t>(i) * n + k] += t * root[static_cast<size_t>(e) * n + k];
    }
  for (int i = 0; i < n; ++i)
    for (int k = i + 1; k < n; ++k) {  // symmetrise rounding
      const double s = 0.5 * (m[static_cast<size_t>(i) * n + k] + m[static_cast<size_t>(k) * n + i]);
      m[static_cast<size_t>(i) * n + k] = m[static_cast<size_t>(k) * n + i] = s;
    }
  std::vector<double> mvalues;
  symmetric_eigen(std::move(m), n, &mvalues, nullptr);
  double trace_root = 0.0, trace_a = 0.0, trace_b = 0.0;
  for (double v : mvalues) trace_root += std::sqrt(std::max(v, 0.0));
  for (int i = 0; i < n; ++i)
    trace_a += a.cov[static_cast<size_t>(i) * n + i], trace_b += b.cov[static_cast<size_t>(i) * n + i];
  return std::max(0.0, mean_term + trace_a + trace_b - 2.0 * trace_root);
}

}  // namespace mofa
