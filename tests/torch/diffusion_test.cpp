// Schedule and samplers against problems whose optimal x0 denoiser is known
// in closed form, so any error is the sampler's, not a model's.
//
// Tolerances: every run draws n = 20000 samples per channel from a fixed
// seed (so a test never flakes; the bounds still have to hold for any seed).
// The Monte-Carlo standard error of a mean is sd / sqrt(n) = 0.0071 sd and of
// a variance var * sqrt((kurtosis - 1) / n), 0.010 var for a Gaussian. Bounds
// are 4 standard errors plus the sampler's own discretisation bias where it
// has one (few-step DDPM), measured and stated at each assertion.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "diffusion/sampler.h"
#include "model/generate_request.h"
#include "diffusion/schedule.h"

namespace mofa {
namespace {

constexpr int kSamples = 20000;

class DiffusionTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
  Schedule schedule_;
};

// (B) int64 -> per-batch alpha_bar, (B,1,1) double.
torch::Tensor alpha_bar_at(const Schedule& s, const torch::Tensor& t) {
  std::vector<double> ab(s.num_steps());
  for (int i = 0; i < s.num_steps(); ++i) ab[i] = s.alpha_bar(i);
  const torch::Tensor table = torch::tensor(ab, torch::kFloat64);  // (T)
  return table.index_select(0, t).view({-1, 1, 1});                // (B,1,1)
}

// x0 ~ N(mu_c, var_c) independently per channel c.
Denoiser gaussian_denoiser(const Schedule& s, std::vector<double> mu, std::vector<double> var) {
  return [&s, mu, var](const torch::Tensor& x_t, const torch::Tensor& t) {
    const torch::Tensor ab = alpha_bar_at(s, t);                  // (B,1,1)
    const torch::Tensor a = ab.sqrt();                            // (B,1,1)
    const torch::Tensor m = torch::tensor(mu, torch::kFloat64);   // (C)
    const torch::Tensor v = torch::tensor(var, torch::kFloat64);  // (C)
    const torch::Tensor x = x_t.to(torch::kFloat64);              // (B,T,C)
    const torch::Tensor gain = a * v / (ab * v + (1.0 - ab));     // (B,1,C)
    return (m + gain * (x - a * m)).to(torch::kFloat32);          // (B,T,C)
  };
}

struct Mixture {
  std::vector<double> w, m, v;
  double mean() const {
    double r = 0;
    for (size_t k = 0; k < w.size(); ++k) r += w[k] * m[k];
    return r;
  }
  double variance() const {
    double r = 0;
    for (size_t k = 0; k < w.size(); ++k) r += w[k] * (v[k] + m[k] * m[k]);
    return r - mean() * mean();
  }
  // Central fourth moment / variance^2, for the variance's standard error.
  double kurtosis() const {
    const double mu = mean();
    double m4 = 0;
    for (size_t k = 0; k < w.size(); ++k) {
      const double d = m[k] - mu;
      m4 += w[k] * (d * d * d * d + 6 * d * d * v[k] + 3 * v[k] * v[k]);
    }
    return m4 / (variance() * variance());
  }
};

// 1-D mixture of Gaussians: x_t | k ~ N(a m_k, ab v_k + 1 - ab), so
// E[x0 | x_t] = sum_k r_k(x_t) (m_k + a v_k / (ab v_k + 1 - ab) (x_t - a m_k))
// with responsibilities r_k from the log-densities (max subtracted).
Denoiser mixture_denoiser(const Schedule& s, Mixture mix) {
  return [&s, mix](const torch::Tensor& x_t, const torch::Tensor& t) {
    const torch::Tensor ab = alpha_bar_at(s, t);  // (B,1,1)
    const torch::Tensor a = ab.sqrt();            // (B,1,1)
    const torch::Tensor x = x_t.to(torch::kFloat64);
    std::vector<torch::Tensor> logp, post;  // K of (B,T,C)
    for (size_t k = 0; k < mix.w.size(); ++k) {
      const torch::Tensor var_t = ab * mix.v[k] + (1.0 - ab);  // (B,1,1)
      const torch::Tensor d = x - a * mix.m[k];                // (B,T,C)
      logp.push_back(std::log(mix.w[k]) - 0.5 * var_t.log() - 0.5 * d * d / var_t);
      post.push_back(mix.m[k] + a * mix.v[k] / var_t * d);
    }
    torch::Tensor top = logp[0];
    for (const torch::Tensor& l : logp) top = torch::maximum(top, l);  // (B,T,C)
    torch::Tensor num = torch::zeros_like(x), den = torch::zeros_like(x);
    for (size_t k = 0; k < logp.size(); ++k) {
      const torch::Tensor e = (logp[k] - top).exp();  // (B,T,C)
      num += e * post[k];
      den += e;
    }
    return (num / den).to(torch::kFloat32);  // (B,T,C)
  };
}

// 2-D Gaussian, zero mean, unit variances, correlation rho:
// E[x0 | x_t] = a S (ab S + (1 - ab) I)^-1 x_t.
Denoiser correlated_denoiser(const Schedule& s, double rho) {
  return [&s, rho](const torch::Tensor& x_t, const torch::Tensor& t) {
    const torch::Tensor ab = alpha_bar_at(s, t);  // (B,1,1)
    const torch::Tensor cov = torch::tensor({1.0, rho, rho, 1.0}, torch::kFloat64).view({1, 2, 2});
    const torch::Tensor eye = torch::eye(2, torch::kFloat64).view({1, 2, 2});
    const torch::Tensor gain =
        ab.sqrt() * torch::matmul(cov, torch::inverse(ab * cov + (1.0 - ab) * eye));  // (B,2,2)
    // gain is symmetric (S and (ab S + c I)^-1 commute), so x @ gain applies it.
    return torch::matmul(x_t.to(torch::kFloat64), gain).to(torch::kFloat32);  // (B,T,2)
  };
}

struct Moments {
  double mean, var;
};

// Per channel over all samples: x (B,T,C) -> channel c's mean and variance.
Moments moments(const torch::Tensor& x, int64_t c) {
  const torch::Tensor v = x.select(-1, c).to(torch::kFloat64).flatten();
  return {v.mean().item<double>(), v.var(/*unbiased=*/false).item<double>()};
}

SampleOptions options(int steps, uint64_t seed = 1) {
  SampleOptions o;
  o.steps = steps;
  o.seed = seed;
  return o;
}

// ---------------------------------------------------------------------------
// Schedule

TEST_F(DiffusionTest, ScheduleMatchesCosineClosedForm) {
  const double pi = 3.14159265358979323846;
  const double s = 0.008, T = 1000;
  auto f = [&](double u) { return std::pow(std::cos((u + s) / (1 + s) * pi / 2), 2); };
  ASSERT_EQ(schedule_.num_steps(), 1000);
  for (int t = 0; t < 999; ++t) {
    const double closed = f((t + 1) / T) / f(0);
    ASSERT_NEAR(schedule_.alpha_bar(t), closed, 1e-12 + 1e-9 * closed) << "t=" << t;
    ASSERT_NEAR(schedule_.beta(t), 1 - f((t + 1) / T) / f(t / T), 1e-12) << "t=" << t;
    ASSERT_LT(schedule_.beta(t), 0.999);
    ASSERT_NEAR(schedule_.sqrt_alpha_bar(t), std::sqrt(closed), 1e-9);
    ASSERT_NEAR(schedule_.sqrt_one_minus_alpha_bar(t), std::sqrt(1 - closed), 1e-9);
    ASSERT_NEAR(schedule_.lambda(t), 0.5 * std::log(closed / (1 - closed)), 1e-6);
    if (t > 0) {
      ASSERT_LT(schedule_.lambda(t), schedule_.lambda(t - 1));
    }
  }
  // f(1) = 0 would make the last beta 1; the clip keeps x_T a (tiny) trace of x0.
  EXPECT_DOUBLE_EQ(schedule_.beta(999), 0.999);
  EXPECT_NEAR(schedule_.alpha_bar(999), schedule_.alpha_bar(998) * 0.001, 1e-18);
  EXPECT_GT(schedule_.alpha_bar(999), 0.0);
  EXPECT_TRUE(std::isfinite(schedule_.lambda(999)));
  EXPECT_DOUBLE_EQ(Schedule::cosine_alpha_bar(0.0), 1.0);
}

TEST_F(DiffusionTest, QSampleIsTheForwardMarginal) {
  const torch::Tensor x0 = torch::full({3, 2, 2}, 2.0f);
  const torch::Tensor noise = torch::ones({3, 2, 2});
  const torch::Tensor t = torch::tensor({0, 500, 999}, torch::kInt64);
  const torch::Tensor x = schedule_.q_sample(x0, t, noise);  // (3,2,2)
  for (int b = 0; b < 3; ++b) {
    const int tb = t[b].item<int>();
    const double want = 2.0 * schedule_.sqrt_alpha_bar(tb) + schedule_.sqrt_one_minus_alpha_bar(tb);
    EXPECT_NEAR(x[b][1][1].item<float>(), want, 1e-6);
  }
}

TEST_F(DiffusionTest, TimestepsAreStrictlyDecreasingFromTminus1ToZero) {
  for (Spacing sp : {Spacing::kTime, Spacing::kLogSnr}) {
    for (int steps : {1, 2, 3, 10, 35, 100, 999, 1000, 5000}) {
      const std::vector<int> ts = schedule_.timesteps(steps, sp);
      ASSERT_EQ(static_cast<int>(ts.size()), std::min(steps, 1000));
      EXPECT_EQ(ts.front(), 999);
      if (steps > 1) {
        EXPECT_EQ(ts.back(), 0);
      }
      for (size_t i = 1; i < ts.size(); ++i) ASSERT_LT(ts[i], ts[i - 1]) << steps;
    }
  }
}

// ---------------------------------------------------------------------------
// Samplers on the toy problems

struct Case {
  const char* sampler;
  int steps;
  double var_bias;  // allowed |var / var_true - 1| beyond Monte-Carlo error
};

// Bias allowances, from the runs' printed lines and the ODE test below.
// DDPM at 1000 steps and DPM-Solver++(2M) at 35 have none worth stating
// (ODE RMS error 0.7% of sd, so < 2% of variance). DDPM at 100 steps loses
// 4-6% of the variance to the beta-tilde omission described in ddpm.cpp;
// DDIM at 35 steps loses 5-8% (its ODE RMS error is 4.4% of sd).
const Case kCases[] = {
    {"ddpm", 1000, 0.01},
    {"ddpm", 100, 0.06},
    {"ddim", 35, 0.09},
    {"dpmpp", 35, 0.02},
};

TEST_F(DiffusionTest, GaussianMeanAndVariance) {
  const std::vector<double> mu = {1.5, -0.5}, var = {0.25, 4.0};
  const Denoiser d = gaussian_denoiser(schedule_, mu, var);
  for (const Case& c : kCases) {
    const auto sampler = make_sampler(c.sampler, schedule_);
    const torch::Tensor x = sampler->sample(d, {kSamples / 10, 10, 2}, options(c.steps));  // (B,T,C)
    ASSERT_TRUE(x.defined());
    ASSERT_EQ(x.sizes(), torch::IntArrayRef({kSamples / 10, 10, 2}));
    for (int ch = 0; ch < 2; ++ch) {
      const Moments got = moments(x, ch);
      std::printf("gaussian %-5s %4d steps ch%d: mean %+.4f (want %+.4f) var %.4f (want %.4f, ratio %.4f)\n",
                  c.sampler, c.steps, ch, got.mean, mu[ch], got.var, var[ch], got.var / var[ch]);
      const double sd = std::sqrt(var[ch]);
      EXPECT_NEAR(got.mean, mu[ch], 4 * sd / std::sqrt(kSamples)) << c.sampler << " " << c.steps;
      EXPECT_NEAR(got.var / var[ch], 1.0, 4 * std::sqrt(2.0 / kSamples) + c.var_bias)
          << c.sampler << " " << c.steps;
    }
  }
}

TEST_F(DiffusionTest, MixtureMeanVarianceAndModes) {
  const Mixture mix{{0.3, 0.7}, {-2.0, 1.5}, {0.25, 0.5}};
  const Denoiser d = mixture_denoiser(schedule_, mix);
  const double mean = mix.mean(), var = mix.variance(), kurt = mix.kurtosis();
  for (const Case& c : kCases) {
    const auto sampler = make_sampler(c.sampler, schedule_);
    const torch::Tensor x = sampler->sample(d, {kSamples / 10, 10, 1}, options(c.steps, 7));  // (B,T,1)
    ASSERT_TRUE(x.defined());
    const Moments got = moments(x, 0);
    // Mass of the left mode: the densities cross near -0.5, where both are ~0.
    const double left = x.lt(-0.5).to(torch::kFloat64).mean().item<double>();
    std::printf(
        "mixture  %-5s %4d steps: mean %+.4f (want %+.4f) var %.4f (want %.4f, ratio %.4f) left %.4f (0.3)\n",
        c.sampler, c.steps, got.mean, mean, got.var, var, got.var / var, left);
    EXPECT_NEAR(got.mean, mean, 4 * std::sqrt(var / kSamples)) << c.sampler << " " << c.steps;
    EXPECT_NEAR(got.var / var, 1.0, 4 * std::sqrt((kurt - 1) / kSamples) + c.var_bias)
        << c.sampler << " " << c.steps;
    EXPECT_NEAR(left, 0.3, 4 * std::sqrt(0.3 * 0.7 / kSamples) + 0.01) << c.sampler << " " << c.steps;
  }
}

// DDIM and DPM-Solver++ are both solvers of the probability-flow ODE, whose
// exact solution for Gaussian data is the affine map
//   x0 = mu + sd (x_T - a_T mu) / sqrt(ab_T var + 1 - ab_T).
// Comparing each sample with it for the same x_T measures the discretisation
// error alone, without Monte-Carlo noise.
TEST_F(DiffusionTest, DpmSolverAtLeastAsAccurateAsDdim) {
  const std::vector<double> mu = {1.5}, var = {0.25};
  const Denoiser exact = gaussian_denoiser(schedule_, mu, var);
  auto ode_error = [&](const Sampler& s, int steps) {
    torch::Tensor x_start;
    const Denoiser d = [&](const torch::Tensor& x_t, const torch::Tensor& t) {
      if (!x_start.defined()) x_start = x_t.clone();
      return exact(x_t, t);
    };
    const torch::Tensor x = s.sample(d, {kSamples, 1, 1}, options(steps, 3)).to(torch::kFloat64);
    const double ab = schedule_.alpha_bar(999);
    const torch::Tensor want = mu[0] + std::sqrt(var[0]) *
                                           (x_start.to(torch::kFloat64) - std::sqrt(ab) * mu[0]) /
                                           std::sqrt(ab * var[0] + 1 - ab);
    return (x - want).pow(2).mean().sqrt().item<double>();  // RMS over samples
  };
  const auto ddim = make_sampler("ddim", schedule_);
  const auto ddim_lsnr = make_ddim_sampler(schedule_, Spacing::kLogSnr);
  const auto dpm_time = make_dpmpp_2m_sampler(schedule_, Spacing::kTime);
  const auto dpm_lsnr = make_dpmpp_2m_sampler(schedule_, Spacing::kLogSnr);
  const auto dpm = make_sampler("dpmpp", schedule_);
  for (int steps : {5, 10, 20, 35, 50, 100}) {
    const double e_ddim = ode_error(*ddim, steps), e_time = ode_error(*dpm_time, steps);
    const double e_lsnr = ode_error(*dpm_lsnr, steps), e_dpm = ode_error(*dpm, steps);
    std::printf("ODE RMS error %2d steps: ddim %.2e ddim(logsnr) %.2e dpmpp(time) %.2e  dpmpp(logsnr) %.2e\n",
                steps, e_ddim, ode_error(*ddim_lsnr, steps), e_time, e_lsnr);
    EXPECT_LE(e_dpm, e_ddim) << steps;
    if (steps == 35) {
      EXPECT_LT(e_dpm, 1e-2 * std::sqrt(var[0]));
    }
  }
}

// ---------------------------------------------------------------------------
// Contract: step count, determinism, cancellation

TEST_F(DiffusionTest, DenoiserCalledOncePerStepWithItsTimesteps) {
  const Denoiser g = gaussian_denoiser(schedule_, {0.0}, {1.0});
  for (const char* name : {"ddpm", "ddim", "dpmpp"}) {
    std::vector<int64_t> seen;
    const Denoiser d = [&](const torch::Tensor& x_t, const torch::Tensor& t) {
      EXPECT_EQ(t.scalar_type(), torch::kInt64);
      EXPECT_EQ(t.size(0), x_t.size(0));
      seen.push_back(t[0].item<int64_t>());
      return g(x_t, t);
    };
    std::vector<int> progress;
    SampleOptions o = options(12);
    o.on_step = [&](int step, int steps) {
      EXPECT_EQ(steps, 12);
      progress.push_back(step);
      return true;
    };
    ASSERT_TRUE(make_sampler(name, schedule_)->sample(d, {4, 3, 1}, o).defined());
    ASSERT_EQ(seen.size(), 12u) << name;
    EXPECT_EQ(seen.front(), 999) << name;
    EXPECT_EQ(seen.back(), 0) << name;
    for (int i = 0; i < 12; ++i) EXPECT_EQ(progress[i], i + 1);
  }
  EXPECT_EQ(make_sampler("euler", schedule_), nullptr);
  for (const char* name : kSamplerNames) EXPECT_STREQ(make_sampler(name, schedule_)->name(), name);
}

TEST_F(DiffusionTest, SameSeedSameBitsAndGlobalRngIgnored) {
  const Denoiser d = mixture_denoiser(schedule_, {{0.5, 0.5}, {-1.0, 1.0}, {0.1, 0.1}});
  for (const char* name : {"ddpm", "ddim", "dpmpp"}) {
    const auto s = make_sampler(name, schedule_);
    torch::manual_seed(1);
    const torch::Tensor a = s->sample(d, {8, 16, 3}, options(20, 42));
    torch::manual_seed(2);
    (void)torch::randn({100});
    const torch::Tensor b = s->sample(d, {8, 16, 3}, options(20, 42));
    const torch::Tensor c = s->sample(d, {8, 16, 3}, options(20, 43));
    EXPECT_TRUE(torch::equal(a, b)) << name;
    EXPECT_FALSE(torch::equal(a, c)) << name;
  }
}

TEST_F(DiffusionTest, CancelReturnsUndefinedAndStopsCallingTheModel) {
  const Denoiser g = gaussian_denoiser(schedule_, {0.0}, {1.0});
  for (const char* name : {"ddpm", "ddim", "dpmpp"}) {
    int calls = 0;
    const Denoiser d = [&](const torch::Tensor& x_t, const torch::Tensor& t) {
      ++calls;
      return g(x_t, t);
    };
    SampleOptions o = options(35);
    o.on_step = [](int step, int) { return step < 5; };
    EXPECT_FALSE(make_sampler(name, schedule_)->sample(d, {2, 4, 1}, o).defined()) << name;
    EXPECT_EQ(calls, 5) << name;
  }
}

// ---------------------------------------------------------------------------
// Exact keyframes

TEST_F(DiffusionTest, KnownValuesComeBackExactly) {
  const Denoiser d = gaussian_denoiser(schedule_, {0.3, -1.0, 2.0}, {1.0, 0.5, 2.0});
  const int64_t B = 4, T = 30, C = 3;
  const torch::Tensor known = torch::randn({B, T, C}) * 3;  // far from the prior on purpose
  torch::Tensor mask = torch::zeros({1, T, 1});             // broadcast: frames 0, 10 and 29 for all
  mask.index_put_({0, 0, 0}, 1.0);
  mask.index_put_({0, 10, 0}, 1.0);
  mask.index_put_({0, 29, 0}, 1.0);
  const torch::Tensor full = mask.expand({B, T, C}).to(torch::kBool);
  for (const char* name : {"ddpm", "ddim", "dpmpp"}) {
    for (int steps : {1, 2, 35}) {
      SampleOptions o = options(steps, 5);
      o.known = &known;
      o.known_mask = &mask;
      const torch::Tensor x = make_sampler(name, schedule_)->sample(d, {B, T, C}, o);
      EXPECT_TRUE(torch::equal(x.masked_select(full), known.masked_select(full))) << name << " " << steps;
      EXPECT_FALSE(torch::equal(x.masked_select(~full), known.masked_select(~full))) << name << " " << steps;
    }
  }
}

// x0 ~ N(0, [[1, .9], [.9, 1]]); dim 0 imputed at k = 1.5. The conditional
// of dim 1 is N(0.9 k, 1 - 0.81) = N(1.35, 0.19); its prior is N(0, 1).
//
// With an unconditional denoiser, replacement conditions the neighbour only
// partly: the model reads the known channel through x_t, i.e. through noise,
// so while the noise is high it barely moves dim 1 towards 0.9 k, and what
// is decided then is not revisited. Measured at 20k samples: DDPM 1000 steps
// mean 0.94 var 0.36; DDPM 100: 0.94 / 0.34; DDIM 35: 0.67 / 0.49;
// DPM-Solver++ 35: 0.68 / 0.53. This is the known limit of the replacement
// method (Ho et al. 2022, "Video Diffusion Models", sec. 3.1; Lugmayr et al.
// 2022, RePaint). The MoFA network also takes the keyframes as input, which
// is where full conditioning comes from (second test); imputation then only
// guarantees the exact values. This test pins the partial pull so a
// regression (e.g. imputing only at the end: mean 0, var 1) shows.
TEST_F(DiffusionTest, ImputationPullsNeighboursOfAnUnconditionalModel) {
  const double rho = 0.9, k = 1.5;
  const double want_mean = rho * k, want_var = 1 - rho * rho;
  const Denoiser d = correlated_denoiser(schedule_, rho);
  const torch::Tensor known = torch::full({1, 1, 2}, static_cast<float>(k));
  const torch::Tensor mask = torch::tensor({1.0f, 0.0f}).view({1, 1, 2});
  for (const Case& c : kCases) {
    SampleOptions o = options(c.steps, 11);
    o.known = &known;
    o.known_mask = &mask;
    const torch::Tensor x = make_sampler(c.sampler, schedule_)->sample(d, {kSamples / 10, 10, 2}, o);
    const Moments m0 = moments(x, 0), m1 = moments(x, 1);
    std::printf("impute   %-5s %4d steps: dim1 mean %.4f (conditional %.4f) var %.4f (conditional %.4f)\n",
                c.sampler, c.steps, m1.mean, want_mean, m1.var, want_var);
    EXPECT_EQ(m0.mean, k);
    EXPECT_EQ(m0.var, 0.0);
    // At least 45% of the way from the prior mean, 65% for the SDE sampler.
    const double pull = std::string(c.sampler) == "ddpm" ? 0.65 : 0.45;
    EXPECT_GT(m1.mean, pull * want_mean) << c.sampler;
    EXPECT_LT(m1.mean, want_mean) << c.sampler;
    EXPECT_LT(m1.var, 0.6) << c.sampler;
    EXPECT_GT(m1.var, want_var) << c.sampler;
  }
}

// A keyframe-conditioned model (what the MoFA network approximates) with an
// error at the keyframe: it predicts k + 0.5 for dim 0 and the exact
// conditional E[x0_1 | x_t, x0_0 = k] for dim 1. Imputation must remove the
// error exactly and leave dim 1 at the conditional N(0.9 k, 0.19), within
// Monte-Carlo error plus each sampler's variance bias.
TEST_F(DiffusionTest, ImputationOnAConditionedModelGivesTheConditional) {
  const double rho = 0.9, k = 1.5;
  const double m = rho * k, v = 1 - rho * rho;
  const Denoiser d = [&](const torch::Tensor& x_t, const torch::Tensor& t) {
    const torch::Tensor ab = alpha_bar_at(schedule_, t).squeeze(-1);                       // (B,1)
    const torch::Tensor a = ab.sqrt();                                                     // (B,1)
    const torch::Tensor u = x_t.select(-1, 1).to(torch::kFloat64);                         // (B,T)
    const torch::Tensor x0_1 = m + a * v / (ab * v + 1 - ab) * (u - a * m);                // (B,T)
    return torch::stack({torch::full_like(x0_1, k + 0.5), x0_1}, -1).to(torch::kFloat32);  // (B,T,2)
  };
  const torch::Tensor known = torch::full({1, 1, 2}, static_cast<float>(k));
  const torch::Tensor mask = torch::tensor({1.0f, 0.0f}).view({1, 1, 2});
  for (const Case& c : kCases) {
    if (c.steps > 100) continue;  // 1000-step DDPM adds run time, not coverage
    SampleOptions o = options(c.steps, 13);
    o.known = &known;
    o.known_mask = &mask;
    const torch::Tensor x = make_sampler(c.sampler, schedule_)->sample(d, {kSamples / 10, 10, 2}, o);
    const Moments m0 = moments(x, 0), m1 = moments(x, 1);
    std::printf("cond     %-5s %4d steps: dim1 mean %.4f (want %.4f) var %.4f (want %.4f)\n", c.sampler,
                c.steps, m1.mean, m, m1.var, v);
    EXPECT_EQ(m0.mean, k);
    EXPECT_EQ(m0.var, 0.0);
    EXPECT_NEAR(m1.mean, m, 4 * std::sqrt(v / kSamples)) << c.sampler;
    EXPECT_NEAR(m1.var / v, 1.0, 4 * std::sqrt(2.0 / kSamples) + c.var_bias) << c.sampler;
  }
}

}  // namespace
}  // namespace mofa
