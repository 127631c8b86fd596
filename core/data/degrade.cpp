#include "data/degrade.h"

#include <cmath>
#include <random>

namespace mofa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Box-Muller over the raw engine output: reproducible across standard
// libraries, unlike std::normal_distribution.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace

Clip degrade(const Clip& clip, const DegradeParams& params) {
  Clip out = clip;
  const int frames = clip.num_frames;
  if (frames <= 0 || clip.num_joints() == 0) return out;
  Gaussian g(params.seed);
  // Whole-clip draws first, in a fixed order, so a parameter set to zero
  // does not shift the per-frame noise of the others.
  const double scale = 1.0 + params.scale_std * g.next();
  const double depth_scale = 1.0 + params.depth_scale_std * g.next();
  const double camera_yaw = 2.0 * kPi * g.uniform();
  const double ax = std::sin(camera_yaw), az = std::cos(camera_yaw);  // depth axis on the ground
  const double dt = 1.0 / clip.fps;
  const double tau = params.depth_time_s > 0.0f ? params.depth_time_s : 1.0;
  const double keep = std::exp(-dt / tau);
  const double fresh = params.depth_error_cm * std::sqrt(1.0 - keep * keep);
  const double step = params.drift_cm_per_sqrt_s * std::sqrt(dt);
  const double heading_sd = params.heading_jitter_deg * kPi / 180.0;

  const Vec3 start = clip.root_positions[0];
  double drift_x = 0.0, drift_z = 0.0;
  double depth_error = params.depth_error_cm * g.next();  // start in the stationary state
  for (int f = 0; f < frames; ++f) {
    // Seven draws per frame whatever the parameters, for the reason above.
    const double n_drift_x = g.next(), n_drift_z = g.next(), n_depth = g.next();
    const double n_jx = g.next(), n_jy = g.next(), n_jz = g.next(), n_heading = g.next();
    if (f > 0) {
      drift_x += step * n_drift_x;
      drift_z += step * n_drift_z;
      depth_error = keep * depth_error + fresh * n_depth;
    }
    const Vec3& p = clip.root_positions[f];
    double dx = (p.x - start.x) * scale, dz = (p.z - start.z) * scale;
    const double along = dx * ax + dz * az;
    const double stretch = along * (depth_scale - 1.0) + depth_error;
    dx += stretch * ax;
    dz += stretch * az;
    out.root_positions[f] = Vec3(static_cast<float>(start.x + dx + drift_x + params.jitter_cm * n_jx),
                                 static_cast<float>(p.y + params.jitter_cm * n_jy),
                                 static_cast<float>(start.z + dz + drift_z + params.jitter_cm * n_jz));
    if (heading_sd > 0.0) {
      Quat& root = out.frame_rotations(f)[0];
      root = glm::normalize(quat_from_yaw(static_cast<float>(heading_sd * n_heading)) * root);
    }
  }
  return out;
}

}  // namespace mofa
