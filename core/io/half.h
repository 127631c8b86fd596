// IEEE 754 binary16 <-> binary32 without LibTorch, for fp16 storage in the
// model file. f16_from_f32 rounds to nearest, ties to even, like a hardware
// conversion: values from 65520 up become inf, NaN stays NaN (quiet, sign
// and the top payload bits kept), below 2^-14 gives f16 subnormals.
#pragma once

#include <cstdint>
#include <cstring>

namespace mofa {

inline uint16_t f16_from_f32(float f) {
  uint32_t x;
  std::memcpy(&x, &f, 4);
  const uint16_t sign = static_cast<uint16_t>((x >> 16) & 0x8000u);
  const uint32_t abs = x & 0x7fffffffu;
  if (abs >= 0x7f800000u) {  // inf, or NaN forced quiet so it cannot become inf
    return sign | (abs > 0x7f800000u ? static_cast<uint16_t>(0x7e00u | ((abs >> 13) & 0x3ffu)) : 0x7c00u);
  }
  if (abs >= 0x477ff000u) return sign | 0x7c00u;  // >= 65520: the tie above 65504 goes to inf (even)
  if (abs < 0x38800000u) {
    // Below the smallest normal half (2^-14). Adding 0.5f puts the value
    // where a float's ulp is 2^-24, the half subnormal step, so the FPU's own
    // round-to-nearest-even does the rounding; the low bits are the result.
    float a;
    std::memcpy(&a, &abs, 4);
    a += 0.5f;
    uint32_t r;
    std::memcpy(&r, &a, 4);
    return sign | static_cast<uint16_t>(r - 0x3f000000u);
  }
  // Normal: rebias the exponent (127 -> 15) and round the 13 dropped bits to
  // nearest even; a carry out of the mantissa correctly bumps the exponent.
  const uint32_t odd = (abs >> 13) & 1u;
  return sign | static_cast<uint16_t>((abs - (112u << 23) + 0xfffu + odd) >> 13);
}

inline float f32_from_f16(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 0x1fu, mant = h & 0x3ffu;
  uint32_t x;
  if (exp == 0) {
    // Zero or subnormal: mant * 2^-24, exact in float.
    float v = static_cast<float>(mant) * 5.9604644775390625e-8f;
    std::memcpy(&x, &v, 4);
    x |= sign;
  } else if (exp == 31) {
    x = sign | 0x7f800000u | (mant << 13);
  } else {
    x = sign | ((exp + 112u) << 23) | (mant << 13);
  }
  float f;
  std::memcpy(&f, &x, 4);
  return f;
}

}  // namespace mofa
