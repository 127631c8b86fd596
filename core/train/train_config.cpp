#include "train/train_config.h"

#include "io/assignments.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mofa {
namespace {

using nlohmann::json;

// Reads j[key] into *out when present; false with *error naming the field
// for a wrong type or a value outside [lo, hi].
template <typename T>
bool read_field(const json& j, const std::string& prefix, const char* key, T* out, double lo, double hi,
                std::string* error) {
  if (!j.contains(key)) return true;
  const json& v = j.at(key);
  const std::string name = prefix + key;
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) return *error = name + ": expected a boolean", false;
    *out = v.get<bool>();
    return true;
  } else {
    if (!v.is_number()) return *error = name + ": expected a number", false;
    if (std::is_integral_v<T> && !v.is_number_integer())
      return *error = name + ": expected an integer", false;
    const double d = v.get<double>();
    if (!(d >= lo && d <= hi)) {
      *error = name + ": " + v.dump() + " is outside [" + json(lo).dump() + ", " + json(hi).dump() + "]";
      return false;
    }
    *out = v.get<T>();
    return true;
  }
}

}  // namespace

bool parse_loss_weights(const std::string& text, LossWeights* w, std::string* error) {
  std::vector<std::pair<std::string, std::string>> items;
  if (!split_assignments(text, "loss weights", &items, error)) return false;
  for (const auto& [name, value] : items) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (*end != '\0' || !(v >= 0) || !std::isfinite(v)) {
      return *error = "loss weights: bad value in '" + name + "=" + value + "'", false;
    }
    float* slot = name == "rot"       ? &w->rot
                  : name == "traj"    ? &w->traj
                  : name == "vel"     ? &w->vel
                  : name == "acc"     ? &w->acc
                  : name == "joint"   ? &w->joint
                  : name == "foot"    ? &w->foot
                  : name == "gpos"    ? &w->gpos
                  : name == "gvel"    ? &w->gvel
                  : name == "contact" ? &w->contact
                                      : nullptr;
    if (!slot) {
      return *error =
                 "loss weights: unknown term '" + name + "' (rot traj vel acc joint foot gpos gvel contact)",
             false;
    }
    *slot = static_cast<float>(v);
  }
  return true;
}

json train_config_to_json(const TrainConfig& c) {
  const LossWeights& w = c.weights;
  const TrajMaskConfig& m = c.traj_mask;
  return {
      {"batch", c.batch},
      {"frames", c.frames},
      {"lq_ratio", c.lq_ratio},
      {"curriculum_lo", c.curriculum_lo},
      {"spacing_max", c.spacing_max},
      {"traj_mask",
       {{"dense", m.dense},
        {"ground", m.ground},
        {"facing", m.facing},
        {"sparse", m.sparse},
        {"none", m.none},
        {"drawn", m.drawn},
        {"sparse_min", m.sparse_min},
        {"sparse_max", m.sparse_max},
        {"drawn_every_min", m.drawn_every_min},
        {"drawn_every_max", m.drawn_every_max},
        {"drawn_turn_deg", m.drawn_turn_deg}}},
      {"partial_keys", c.partial_keys},
      {"weights",
       {{"rot", w.rot},
        {"traj", w.traj},
        {"vel", w.vel},
        {"acc", w.acc},
        {"joint", w.joint},
        {"foot", w.foot},
        {"gpos", w.gpos},
        {"gvel", w.gvel},
        {"contact", w.contact}}},
      {"lr_max", c.lr_max},
      {"weight_decay", c.weight_decay},
      {"pct_start", c.pct_start},
      {"div_factor", c.div_factor},
      {"final_div_factor", c.final_div_factor},
      {"cycle_momentum", c.cycle_momentum},
      {"base_momentum", c.base_momentum},
      {"max_momentum", c.max_momentum},
      {"beta2", c.beta2},
      {"grad_clip", c.grad_clip},
      {"ema_decay", c.ema_decay},
      {"ema_warmup", c.ema_warmup},
      {"diffusion_steps", c.diffusion_steps},
      {"seed", c.seed},
      {"bf16", c.bf16},
  };
}

bool train_config_from_json(const json& j, TrainConfig* out, std::string* error) {
  if (!j.is_object()) return *error = "train config: expected an object", false;
  TrainConfig c = *out;
  // Conditions added since the first runs: a config that does not name them
  // is from a run that had none.
  c.traj_mask.drawn = 0.0f;
  c.partial_keys = 0.0f;
  const double big = 1e12;
  bool ok = read_field(j, "", "batch", &c.batch, 1, 1 << 20, error) &&
            read_field(j, "", "frames", &c.frames, 2, 1 << 20, error) &&
            read_field(j, "", "lq_ratio", &c.lq_ratio, 0, 1, error) &&
            read_field(j, "", "partial_keys", &c.partial_keys, 0, 1, error) &&
            read_field(j, "", "spacing_max", &c.spacing_max, 1, 1 << 20, error) &&
            read_field(j, "", "lr_max", &c.lr_max, 0, 10, error) &&
            read_field(j, "", "weight_decay", &c.weight_decay, 0, 10, error) &&
            read_field(j, "", "pct_start", &c.pct_start, 0, 1, error) &&
            read_field(j, "", "div_factor", &c.div_factor, 1e-12, big, error) &&
            read_field(j, "", "final_div_factor", &c.final_div_factor, 1e-12, big, error) &&
            read_field(j, "", "cycle_momentum", &c.cycle_momentum, 0, 0, error) &&
            read_field(j, "", "base_momentum", &c.base_momentum, 0, 1, error) &&
            read_field(j, "", "max_momentum", &c.max_momentum, 0, 1, error) &&
            read_field(j, "", "beta2", &c.beta2, 0, 1, error) &&
            read_field(j, "", "grad_clip", &c.grad_clip, -big, big, error) &&
            read_field(j, "", "ema_decay", &c.ema_decay, 0, 1, error) &&
            read_field(j, "", "ema_warmup", &c.ema_warmup, 0, 0, error) &&
            read_field(j, "", "diffusion_steps", &c.diffusion_steps, 1, 1 << 20, error) &&
            read_field(j, "", "seed", &c.seed, 0, 1.8446744073709552e19, error) &&
            read_field(j, "", "bf16", &c.bf16, 0, 0, error);
  if (!ok) return false;
  if (j.contains("curriculum_lo")) {
    const json& v = j.at("curriculum_lo");
    if (!v.is_array() || v.empty()) return *error = "curriculum_lo: expected a non-empty array", false;
    c.curriculum_lo.clear();
    for (const json& e : v) {
      if (!e.is_number_integer() || e.get<int>() < 1)
        return *error = "curriculum_lo: expected integers >= 1", false;
      c.curriculum_lo.push_back(e.get<int>());
    }
  }
  if (j.contains("traj_mask")) {
    const json& m = j.at("traj_mask");
    if (!m.is_object()) return *error = "traj_mask: expected an object", false;
    TrajMaskConfig& t = c.traj_mask;
    ok = read_field(m, "traj_mask.", "dense", &t.dense, 0, big, error) &&
         read_field(m, "traj_mask.", "ground", &t.ground, 0, big, error) &&
         read_field(m, "traj_mask.", "facing", &t.facing, 0, big, error) &&
         read_field(m, "traj_mask.", "sparse", &t.sparse, 0, big, error) &&
         read_field(m, "traj_mask.", "none", &t.none, 0, big, error) &&
         read_field(m, "traj_mask.", "drawn", &t.drawn, 0, big, error) &&
         read_field(m, "traj_mask.", "sparse_min", &t.sparse_min, 1, 1 << 20, error) &&
         read_field(m, "traj_mask.", "sparse_max", &t.sparse_max, 1, 1 << 20, error) &&
         read_field(m, "traj_mask.", "drawn_every_min", &t.drawn_every_min, 1, 1 << 20, error) &&
         read_field(m, "traj_mask.", "drawn_every_max", &t.drawn_every_max, 1, 1 << 20, error) &&
         read_field(m, "traj_mask.", "drawn_turn_deg", &t.drawn_turn_deg, 0, 180, error);
    if (!ok) return false;
  }
  if (j.contains("weights")) {
    const json& w = j.at("weights");
    if (!w.is_object()) return *error = "weights: expected an object", false;
    LossWeights& l = c.weights;
    ok = read_field(w, "weights.", "rot", &l.rot, 0, big, error) &&
         read_field(w, "weights.", "traj", &l.traj, 0, big, error) &&
         read_field(w, "weights.", "vel", &l.vel, 0, big, error) &&
         read_field(w, "weights.", "acc", &l.acc, 0, big, error) &&
         read_field(w, "weights.", "joint", &l.joint, 0, big, error) &&
         read_field(w, "weights.", "foot", &l.foot, 0, big, error) &&
         read_field(w, "weights.", "gpos", &l.gpos, 0, big, error) &&
         read_field(w, "weights.", "gvel", &l.gvel, 0, big, error) &&
         read_field(w, "weights.", "contact", &l.contact, 0, big, error);
    if (!ok) return false;
  }
  for (int lo : c.curriculum_lo) {
    if (lo > c.spacing_max) return *error = "curriculum_lo: every value must be <= spacing_max", false;
  }
  if (c.traj_mask.sparse_min > c.traj_mask.sparse_max) {
    return *error = "traj_mask: sparse_min must be <= sparse_max", false;
  }
  const TrajMaskConfig& t = c.traj_mask;
  if (t.drawn_every_min > t.drawn_every_max)
    return *error = "traj_mask: drawn_every_min must be <= drawn_every_max", false;
  if (t.dense + t.ground + t.facing + t.sparse + t.none + t.drawn <= 0)
    return *error = "traj_mask: all probabilities are 0", false;
  *out = c;
  return true;
}

}  // namespace mofa
