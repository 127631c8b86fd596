// The MoFA network (paper 3.4, appendix A.2). Reads top to bottom:
//
//   1. helpers: counted linear, attention, feed-forward, sinusoids
//   2. layers:  CimLayer (self + cross + FFN), Block (LMRS), TamiLayer
//   3. input preparation: masking, padding, quality
//   4. the model: encoders -> CIM -> LMRS -> LMG (m1); TAMI -> GMG (m2)
//   5. FLOP counting
//
// Design, per sample (B,T) frames, hidden size d:
//   x      = x_t with its 6 trajectory channels zeroed for low-quality
//            samples (QADT's two noise priors in one input projection)
//   z_k    = KPE([keys * key_mask, key_mask])                  linear, 6J+1 -> d
//            (key_joints models: [keys * joint mask, joint mask], 7J -> d,
//            so a key may hold an arm and leave the legs free)
//   z_t    = GTE([traj * traj_mask, traj_mask]) + pos          MLP 12 -> d -> d
//            (low quality: one learnable d-vector instead of GTE, + pos)
//   step   = Linear-SiLU-Linear(sinusoid(t)), added once to the motion stream
//   h      = in_proj(x) + z_k + pos + step
//   CIM    h += SelfAttn(h); h += CrossAttn(h, z_t); h += FFN(h)   (pre-LN)
//   LMRS   L blocks of h += SelfAttn(h); h += FFN(h)
//   m1     = LMG(h) = Linear(LN(h)) -> 6J
//   traj2  = second trajectory MLP (own weights) + pos
//   TAMI   g = h; g += CrossAttn(g, traj2); g += FFN(g)
//   m2     = GMG(g) = Linear(LN(g)) -> 6J + 6
//   contact = Linear(LN(g)) -> F foot-contact logits (when configured): from
//            the global stream, since planting depends on where the body goes
// Why keyframes enter by addition and the trajectory by cross-attention:
// a keyframe constrains its own frame (the same index), while a trajectory
// point says where the body must be and the motion stream has to decide
// which of its frames lead there; attention lets every frame look at the
// whole path. z_k is not a CIM key/value for the same reason.
// Why TAMI's trajectory MLP has its own weights: the GTE's features are
// shaped by keyframe fusion in stage 1; stage 2 needs plain path features.
// Low-quality samples see the "no trajectory" input in TAMI ([0, 0] -> MLP),
// their m2 is not supervised and never meaningful.
//
// Variants (model_config.h): kBase drops LMG and TAMI (GMG reads LMRS, m1 is
// m2's first 6J channels); kFusion adds z_k to h again before TAMI; kNoCim
// builds h = in_proj(x) + z_k + z_t + pos + step with no attention; kNoLmrs
// builds no blocks (ignores lmrs_blocks); kNoTami uses g = h + traj2.
//
// Padding: padded keys get a huge negative score (not -inf: a sample that is
// all padding then yields zeros, not NaN that would poison a batch's
// gradient), padded query rows are zeroed after every attention, and inputs
// are zeroed on padded frames with where() first, so garbage there (even
// NaN) never reaches a real frame. Row-wise ops (linear, LN, FFN) cannot mix
// frames. Dropout acts on every sublayer's output before the residual add.
//
// Attention is written out (not torch::nn::MultiheadAttention) so that the
// FLOP counter sees every product and the code reads as the formulas.
//
// Measured by ModelBench.DISABLED_Timing (AMD EPYC, 2 cores shared with
// other builds at load ~5, LibTorch 1.13 CPU + OpenBLAS, fastest of 8-30):
//   cpu   577k parameters, 0.17 GFLOP per 120-frame forward
//         forward b1x120: 2.9 ms on 1 thread, 5.3 ms on 2
//         train step b64x120 (fwd+bwd+AdamW): 0.81-0.89 s; 0.62-0.67 s on
//         1 thread when the machine was quieter (load ~3)
//   paper 41.3M parameters, 10.2 GFLOP; forward b1x120 124 ms (1 thread)
// On a shared machine run with OMP_WAIT_POLICY=PASSIVE (or 1 thread):
// OpenMP's spinning barriers otherwise made 2 threads 10x slower (forward
// 40-150 ms, step 2.6-12 s).

#include "model/mofa_model.h"

#include <cmath>

namespace mofa {

// 3. input preparation (declared in the header for the private stages).
struct PreparedInput {
  torch::Tensor x;         // (B,T,C) x_t, 0 on padding and on low-quality trajectory channels
  torch::Tensor t;         // (B) int64
  torch::Tensor key_in;    // (B,T,6J+1) [keys * key_mask, key_mask], or (B,T,7J) per joint
  torch::Tensor traj_in;   // (B,T,12) [traj * traj_mask, traj_mask], 0 for low quality
  torch::Tensor high;      // (B,1,1) bool
  torch::Tensor row;       // (B,T,1) float 1 on real frames
  torch::Tensor key_bias;  // (B,1,1,T) float 0 on real frames, kMaskedScore on padding
};

namespace {

// 1. helpers ---------------------------------------------------------------

constexpr double kMaskedScore = -1e9;  // exp() underflows to exactly 0 in float

// Linear layer that adds 2 * in * out per row to *flops when counting.
torch::Tensor linear(torch::nn::Linear& l, const torch::Tensor& x, double* flops) {
  if (flops) {
    const int64_t in = l->options.in_features(), out = l->options.out_features();
    *flops += 2.0 * static_cast<double>(in) * out * static_cast<double>(x.numel() / in);
  }
  return l->forward(x);
}

// Multi-head attention: queries from x, keys and values from ctx.
class AttentionImpl : public torch::nn::Module {
 public:
  AttentionImpl(int d, int heads) : heads_(heads) {
    q_ = register_module("q", torch::nn::Linear(d, d));
    k_ = register_module("k", torch::nn::Linear(d, d));
    v_ = register_module("v", torch::nn::Linear(d, d));
    o_ = register_module("o", torch::nn::Linear(d, d));
  }
  // x (B,T,d), ctx (B,S,d), key_bias (B,1,1,S), row (B,T,1) -> (B,T,d)
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& ctx, const torch::Tensor& key_bias,
                        const torch::Tensor& row, double* flops) {
    const int64_t B = x.size(0), T = x.size(1), d = x.size(2), S = ctx.size(1);
    const int64_t H = heads_, dh = d / H;
    const double scale = 1.0 / std::sqrt(static_cast<double>(dh));
    // Scaling q (B*T*d values) is cheaper than scaling the scores (B*H*T*S).
    torch::Tensor q = (linear(q_, x, flops) * scale).view({B, T, H, dh}).transpose(1, 2);  // (B,H,T,dh)
    torch::Tensor k = linear(k_, ctx, flops).view({B, S, H, dh}).transpose(1, 2);          // (B,H,S,dh)
    torch::Tensor v = linear(v_, ctx, flops).view({B, S, H, dh}).transpose(1, 2);          // (B,H,S,dh)
    torch::Tensor att = torch::matmul(q, k.transpose(-2, -1)) + key_bias;                  // (B,H,T,S)
    att = torch::softmax(att, -1);                                                         // (B,H,T,S)
    torch::Tensor y = torch::matmul(att, v);                                               // (B,H,T,dh)
    if (flops) *flops += 2.0 * (2.0 * B * T * S * d);                                      // QK^T and AV
    y = y.transpose(1, 2).reshape({B, T, d});                                              // (B,T,d)
    return linear(o_, y, flops) * row;                                                     // (B,T,d)
  }

 private:
  int heads_;
  torch::nn::Linear q_{nullptr}, k_{nullptr}, v_{nullptr}, o_{nullptr};
};
TORCH_MODULE(Attention);

// Position-wise feed-forward: Linear(d -> mult d), SiLU, Linear(mult d -> d).
// SiLU, not GELU: as smooth, and LibTorch 1.13's CPU GELU backward is ~3x
// slower (measured 19 vs 7 ms on (64,120,256)), a tenth of a cpu-preset step.
class FeedForwardImpl : public torch::nn::Module {
 public:
  FeedForwardImpl(int d, int mult) {
    a_ = register_module("a", torch::nn::Linear(d, d * mult));
    b_ = register_module("b", torch::nn::Linear(d * mult, d));
  }
  torch::Tensor forward(const torch::Tensor& x, double* flops) {  // (B,T,d) -> (B,T,d)
    return linear(b_, torch::silu(linear(a_, x, flops)), flops);  // (B,T,mult d) inside
  }

 private:
  torch::nn::Linear a_{nullptr}, b_{nullptr};
};
TORCH_MODULE(FeedForward);

// (B) steps -> (B,d) [cos(t w_i) | sin(t w_i)], w_i = 10000^(-i/(d/2)).
torch::Tensor step_sinusoid(const torch::Tensor& t, int d) {
  const int half = d / 2;
  const torch::Tensor i =
      torch::arange(half, torch::TensorOptions().dtype(torch::kFloat32).device(t.device()));
  const torch::Tensor w = torch::exp(i * (-std::log(10000.0) / half));  // (d/2)
  const torch::Tensor a = t.to(torch::kFloat32).unsqueeze(1) * w;       // (B,d/2)
  return torch::cat({torch::cos(a), torch::sin(a)}, 1);                 // (B,d)
}

// (T,d) fixed positional encoding, the same sinusoids over frame indices.
torch::Tensor position_sinusoid(int frames, int d) {
  return step_sinusoid(torch::arange(frames, torch::kInt64), d);  // (T,d)
}

torch::Tensor drop(const torch::Tensor& x, double p, bool training) {
  return p > 0.0 ? torch::dropout(x, p, training) : x;
}

// 2. layers ----------------------------------------------------------------

// CIM layer, pre-LN: h += SelfAttn(h); h += CrossAttn(h, ctx); h += FFN(h).
class CimLayerImpl : public torch::nn::Module {
 public:
  CimLayerImpl(const ModelConfig& c) : p_(c.dropout) {
    const int d = c.d_model;
    ln_self_ = register_module("ln_self", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    self_ = register_module("self", Attention(d, c.heads));
    ln_cross_ = register_module("ln_cross", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    ln_ctx_ = register_module("ln_ctx", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    cross_ = register_module("cross", Attention(d, c.heads));
    ln_ffn_ = register_module("ln_ffn", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    ffn_ = register_module("ffn", FeedForward(d, c.ffn_mult));
  }
  // h (B,T,d), ctx (B,T,d) -> (B,T,d)
  torch::Tensor forward(torch::Tensor h, const torch::Tensor& ctx, const PreparedInput& p, double* flops) {
    const torch::Tensor a = ln_self_(h);                                                          // (B,T,d)
    h = h + drop(self_->forward(a, a, p.key_bias, p.row, flops), p_, is_training());              // (B,T,d)
    const torch::Tensor c = ln_ctx_(ctx);                                                         // (B,T,d)
    h = h + drop(cross_->forward(ln_cross_(h), c, p.key_bias, p.row, flops), p_, is_training());  // (B,T,d)
    return h + drop(ffn_->forward(ln_ffn_(h), flops), p_, is_training());                         // (B,T,d)
  }

 private:
  double p_;
  torch::nn::LayerNorm ln_self_{nullptr}, ln_cross_{nullptr}, ln_ctx_{nullptr}, ln_ffn_{nullptr};
  Attention self_{nullptr}, cross_{nullptr};
  FeedForward ffn_{nullptr};
};
TORCH_MODULE(CimLayer);

// LMRS block, pre-LN transformer: h += SelfAttn(h); h += FFN(h).
class BlockImpl : public torch::nn::Module {
 public:
  BlockImpl(const ModelConfig& c) : p_(c.dropout) {
    const int d = c.d_model;
    ln_self_ = register_module("ln_self", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    self_ = register_module("self", Attention(d, c.heads));
    ln_ffn_ = register_module("ln_ffn", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    ffn_ = register_module("ffn", FeedForward(d, c.ffn_mult));
  }
  torch::Tensor forward(torch::Tensor h, const PreparedInput& p, double* flops) {     // (B,T,d) -> (B,T,d)
    const torch::Tensor a = ln_self_(h);                                              // (B,T,d)
    h = h + drop(self_->forward(a, a, p.key_bias, p.row, flops), p_, is_training());  // (B,T,d)
    return h + drop(ffn_->forward(ln_ffn_(h), flops), p_, is_training());             // (B,T,d)
  }

 private:
  double p_;
  torch::nn::LayerNorm ln_self_{nullptr}, ln_ffn_{nullptr};
  Attention self_{nullptr};
  FeedForward ffn_{nullptr};
};
TORCH_MODULE(Block);

// TAMI layer, pre-LN: g += CrossAttn(g, traj2); g += FFN(g).
class TamiLayerImpl : public torch::nn::Module {
 public:
  TamiLayerImpl(const ModelConfig& c) : p_(c.dropout) {
    const int d = c.d_model;
    ln_cross_ = register_module("ln_cross", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    ln_ctx_ = register_module("ln_ctx", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    cross_ = register_module("cross", Attention(d, c.heads));
    ln_ffn_ = register_module("ln_ffn", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    ffn_ = register_module("ffn", FeedForward(d, c.ffn_mult));
  }
  // g (B,T,d), traj (B,T,d) -> (B,T,d)
  torch::Tensor forward(torch::Tensor g, const torch::Tensor& traj, const PreparedInput& p, double* flops) {
    const torch::Tensor c = ln_ctx_(traj);                                                        // (B,T,d)
    g = g + drop(cross_->forward(ln_cross_(g), c, p.key_bias, p.row, flops), p_, is_training());  // (B,T,d)
    return g + drop(ffn_->forward(ln_ffn_(g), flops), p_, is_training());                         // (B,T,d)
  }

 private:
  double p_;
  torch::nn::LayerNorm ln_cross_{nullptr}, ln_ctx_{nullptr}, ln_ffn_{nullptr};
  Attention cross_{nullptr};
  FeedForward ffn_{nullptr};
};
TORCH_MODULE(TamiLayer);

// 3. input preparation -----------------------------------------------------

// A mask input as bool of `shape`; `fallback` where it was left undefined.
torch::Tensor mask_or(const torch::Tensor& m, torch::IntArrayRef shape, bool fallback,
                      const torch::Tensor& like) {
  if (!m.defined()) return torch::full(shape, fallback, like.options().dtype(torch::kBool));
  TORCH_CHECK(m.sizes() == shape, "MofaModel: mask of shape ", m.sizes(), ", expected ", shape);
  return m.to(torch::kBool);
}

PreparedInput prepare(const ModelInput& in, const ModelConfig& c) {
  const int64_t J6 = c.local_channels(), C = c.motion_channels();
  TORCH_CHECK(in.x_t.defined() && in.x_t.dim() == 3 && in.x_t.size(2) == C, "MofaModel: x_t must be (B,T,", C,
              "), got ", in.x_t.defined() ? in.x_t.sizes() : torch::IntArrayRef{});
  const int64_t B = in.x_t.size(0), T = in.x_t.size(1);
  TORCH_CHECK(T >= 1 && T <= c.max_frames, "MofaModel: ", T, " frames, at most ", c.max_frames);
  TORCH_CHECK(in.t.defined() && in.t.sizes() == torch::IntArrayRef{B}, "MofaModel: t must be (B)");
  const torch::Tensor& x_t = in.x_t;  // (B,T,C)

  PreparedInput p;
  const torch::Tensor valid = mask_or(in.valid, {B, T}, true, x_t);           // (B,T) bool
  const torch::Tensor v = valid.unsqueeze(-1);                                // (B,T,1)
  p.high = mask_or(in.high, {B}, true, x_t).view({B, 1, 1});                  // (B,1,1)
  p.row = v.to(x_t.scalar_type());                                            // (B,T,1)
  p.key_bias = torch::where(valid, 0.0, kMaskedScore).to(x_t.scalar_type());  // (B,T)
  p.key_bias = p.key_bias.view({B, 1, 1, T});                                 // (B,1,1,T)
  p.t = in.t.to(torch::kInt64);                                               // (B)

  // The trajectory channels of x_t exist only for high-quality samples.
  const torch::Tensor keep_local = torch::ones({B, 1, J6}, x_t.options().dtype(torch::kBool));  // (B,1,6J)
  const torch::Tensor keep_traj = p.high.expand({B, 1, 6});                                     // (B,1,6)
  const torch::Tensor keep = torch::cat({keep_local, keep_traj}, 2) & v;                        // (B,T,C)
  p.x = torch::where(keep, x_t, torch::zeros({}, x_t.options()));                               // (B,T,C)

  const torch::Tensor zero = torch::zeros({}, x_t.options());
  if (in.keys.defined()) {
    TORCH_CHECK(in.keys.sizes() == torch::IntArrayRef({B, T, J6}), "MofaModel: keys must be (B,T,", J6, ")");
  }
  const torch::Tensor km = mask_or(in.key_mask, {B, T}, false, x_t).unsqueeze(-1) & v;  // (B,T,1)
  torch::Tensor km_rows = km, km_in = km;                                                // (B,T,1) each
  if (c.key_joints) {
    const int64_t J = c.joints;
    km_in = mask_or(in.key_joints, {B, T, J}, true, x_t) & km;         // (B,T,J)
    km_rows = km_in.unsqueeze(-1).expand({B, T, J, 6}).reshape({B, T, J6});  // (B,T,6J)
  } else {
    TORCH_CHECK(!in.key_joints.defined(), "MofaModel: this model takes whole-pose keys only (no key_joints)");
  }
  const torch::Tensor keys = in.keys.defined() ? torch::where(km_rows, in.keys, zero)  // (B,T,6J)
                                               : torch::zeros({B, T, J6}, x_t.options());
  p.key_in = torch::cat({keys, km_in.to(x_t.scalar_type())}, 2);  // (B,T,6J+1) or (B,T,7J)

  if (in.traj.defined()) {
    TORCH_CHECK(in.traj.sizes() == torch::IntArrayRef({B, T, 6}), "MofaModel: traj must be (B,T,6)");
  }
  const torch::Tensor tm = mask_or(in.traj_mask, {B, T, 6}, false, x_t) & v & p.high;  // (B,T,6)
  const torch::Tensor traj = in.traj.defined() ? torch::where(tm, in.traj, zero)       // (B,T,6)
                                               : torch::zeros({B, T, 6}, x_t.options());
  p.traj_in = torch::cat({traj, tm.to(x_t.scalar_type())}, 2);  // (B,T,12)
  return p;
}

}  // namespace

// 4. the model ---------------------------------------------------------------

MofaModelImpl::MofaModelImpl(const ModelConfig& config) : config_(config) {
  const ModelConfig& c = config_;
  const int d = c.d_model, J6 = c.local_channels(), C = c.motion_channels();
  TORCH_CHECK(d % 2 == 0 && d % c.heads == 0, "MofaModel: d_model must be even and divisible by heads");
  const Variant v = c.variant;

  in_proj_ = register_module("in_proj", torch::nn::Linear(C, d));
  kpe_ = register_module("kpe", torch::nn::Linear(J6 + (c.key_joints ? c.joints : 1), d));
  step_a_ = register_module("step_a", torch::nn::Linear(d, d));
  step_b_ = register_module("step_b", torch::nn::Linear(d, d));
  gte_a_ = register_module("gte_a", torch::nn::Linear(12, d));
  gte_b_ = register_module("gte_b", torch::nn::Linear(d, d));
  traj_null_ = register_parameter("traj_null", torch::randn({d}) * 0.02);

  cim_ = register_module("cim", torch::nn::ModuleList());
  if (v != Variant::kNoCim) {
    for (int i = 0; i < c.cim_layers; ++i) cim_->push_back(CimLayer(c));
  }
  lmrs_ = register_module("lmrs", torch::nn::ModuleList());
  if (v != Variant::kNoLmrs) {
    for (int i = 0; i < c.lmrs_blocks; ++i) lmrs_->push_back(Block(c));
  }
  tami_ = register_module("tami", torch::nn::ModuleList());
  if (v != Variant::kBase) {
    lmg_norm_ = register_module("lmg_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
    lmg_ = register_module("lmg", torch::nn::Linear(d, J6));
    tami_traj_a_ = register_module("tami_traj_a", torch::nn::Linear(12, d));
    tami_traj_b_ = register_module("tami_traj_b", torch::nn::Linear(d, d));
    if (v != Variant::kNoTami) {
      for (int i = 0; i < c.tami_layers; ++i) tami_->push_back(TamiLayer(c));
    }
  }
  gmg_norm_ = register_module("gmg_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  gmg_ = register_module("gmg", torch::nn::Linear(d, C));
  if (c.contact_joints > 0) contact_ = register_module("contact", torch::nn::Linear(d, c.contact_joints));
  pos_ = position_sinusoid(c.max_frames, d);  // (max_frames,d)
}

torch::Tensor MofaModelImpl::local_features(const PreparedInput& p) {
  const int64_t T = p.x.size(1);
  const int d = config_.d_model;
  double* f = flops_;
  const torch::Tensor pos = pos_.slice(0, 0, T).to(p.x.device(), p.x.scalar_type());  // (T,d)

  const torch::Tensor s = step_sinusoid(p.t, d).to(p.x.scalar_type());                     // (B,d)
  const torch::Tensor step = linear(step_b_, torch::silu(linear(step_a_, s, f)), f);       // (B,d)
  const torch::Tensor z_k = linear(kpe_, p.key_in, f);                                     // (B,T,d)
  const torch::Tensor gte = linear(gte_b_, torch::silu(linear(gte_a_, p.traj_in, f)), f);  // (B,T,d)
  // Low quality: one learnable trajectory embedding for every frame.
  const torch::Tensor z_t = torch::where(p.high, gte, traj_null_) + pos;  // (B,T,d)

  torch::Tensor h = linear(in_proj_, p.x, f) + z_k + pos + step.unsqueeze(1);  // (B,T,d)
  if (config_.variant == Variant::kNoCim) {
    h = h + z_t;  // (B,T,d)
  } else {
    for (size_t i = 0; i < cim_->size(); ++i)
      h = cim_->ptr<CimLayerImpl>(i)->forward(h, z_t, p, f);  // (B,T,d)
  }
  for (size_t i = 0; i < lmrs_->size(); ++i) h = lmrs_->ptr<BlockImpl>(i)->forward(h, p, f);  // (B,T,d)
  return h * p.row;                                                                           // (B,T,d)
}

ModelOutput MofaModelImpl::generate(const torch::Tensor& local, const PreparedInput& p) {
  const Variant v = config_.variant;
  const int64_t T = p.x.size(1), J6 = config_.local_channels();
  double* f = flops_;
  ModelOutput out;
  if (v == Variant::kBase) {
    const torch::Tensor n = gmg_norm_(local);                    // (B,T,d)
    out.m2 = linear(gmg_, n, f) * p.row;                         // (B,T,C)
    out.m1 = out.m2.slice(2, 0, J6);                             // (B,T,6J)
    if (contact_) out.contact = linear(contact_, n, f) * p.row;  // (B,T,F)
    return out;
  }
  out.m1 = linear(lmg_, lmg_norm_(local), f) * p.row;  // (B,T,6J)

  torch::Tensor g = local;                                       // (B,T,d)
  if (v == Variant::kFusion) g = g + linear(kpe_, p.key_in, f);  // (B,T,d) keyframes again
  const torch::Tensor pos = pos_.slice(0, 0, T).to(p.x.device(), p.x.scalar_type());  // (T,d)
  const torch::Tensor traj2 =
      linear(tami_traj_b_, torch::silu(linear(tami_traj_a_, p.traj_in, f)), f) + pos;  // (B,T,d)
  if (v == Variant::kNoTami) {
    g = g + traj2;  // (B,T,d)
  } else {
    for (size_t i = 0; i < tami_->size(); ++i)
      g = tami_->ptr<TamiLayerImpl>(i)->forward(g, traj2, p, f);  // (B,T,d)
  }
  const torch::Tensor n = gmg_norm_(g);                        // (B,T,d)
  out.m2 = linear(gmg_, n, f) * p.row;                         // (B,T,C)
  if (contact_) out.contact = linear(contact_, n, f) * p.row;  // (B,T,F)
  return out;
}

ModelOutput MofaModelImpl::forward(const ModelInput& in) {
  const PreparedInput p = prepare(in, config_);
  return generate(local_features(p), p);
}

torch::Tensor MofaModelImpl::encode_local(const ModelInput& in) {
  return local_features(prepare(in, config_));
}

ModelOutput MofaModelImpl::decode(const torch::Tensor& local, const ModelInput& in) {
  const PreparedInput p = prepare(in, config_);
  TORCH_CHECK(local.dim() == 3 && local.size(0) == p.x.size(0) && local.size(1) == p.x.size(1) &&
                  local.size(2) == config_.d_model,
              "MofaModel::decode: local features must be (B,T,d)");
  return generate(local, p);
}

// 5. FLOP counting -------------------------------------------------------------

double model_forward_flops(MofaModel& model, int frames) {
  const ModelConfig& c = model->config();
  torch::NoGradGuard no_grad;
  ModelInput in;
  in.x_t = torch::zeros({1, frames, c.motion_channels()});  // (1,T,C)
  in.t = torch::zeros({1}, torch::kInt64);                  // (1)
  in.keys = torch::zeros({1, frames, c.local_channels()});  // (1,T,6J)
  in.key_mask = torch::ones({1, frames});                   // (1,T)
  in.traj = torch::zeros({1, frames, 6});                   // (1,T,6)
  in.traj_mask = torch::ones({1, frames, 6});               // (1,T,6)
  in.high = torch::ones({1});                               // (1)
  in.valid = torch::ones({1, frames});                      // (1,T)
  double flops = 0.0;
  // Switched off again even when forward throws (a frames count out of range).
  struct Counting {
    double*& slot;
    ~Counting() { slot = nullptr; }
  } counting{model->flops_};
  model->flops_ = &flops;
  model->forward(in);
  return flops;
}

int64_t parameter_count(MofaModel& model) {
  int64_t n = 0;
  for (const auto& p : model->parameters()) n += p.numel();
  return n;
}

}  // namespace mofa
