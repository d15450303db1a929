#include "core/anim/skinning.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

// The fast path is compiled for AVX2 + FMA per function and chosen at run time, so the
// library still runs on any x86-64 (and builds anywhere else, scalar only).
#if (defined(__x86_64__) || defined(_M_X64)) && (defined(__GNUC__) || defined(__clang__))
#define MEIHUA_SKIN_X86 1
#include <immintrin.h>
#define MEIHUA_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define MEIHUA_SKIN_X86 0
#endif

namespace meihua {
namespace {

constexpr size_t kMaxJoints = 256;  // joint indices are 8 bit

// ---- scalar paths (the reference) --------------------------------------------------

void lbs_scalar(const SkinningJob& job, size_t begin, size_t end) {
  const bool with_normals = !job.normals.empty();
  for (size_t i = begin; i < end; ++i) {
    const glm::u8vec4 j = job.joints[i];
    const glm::vec4 w = job.weights[i];
    glm::mat4 m = job.palette[j.x] * w.x;
    for (int k = 1; k < 4; ++k) {
      if (w[k] != 0.0f) m += job.palette[j[k]] * w[k];
    }
    const glm::vec3 p = job.positions[i];
    job.out_positions[i] = glm::vec3(m[0]) * p.x + glm::vec3(m[1]) * p.y + glm::vec3(m[2]) * p.z + glm::vec3(m[3]);
    if (with_normals) {
      const glm::vec3 n = job.normals[i];
      const glm::vec3 r = glm::vec3(m[0]) * n.x + glm::vec3(m[1]) * n.y + glm::vec3(m[2]) * n.z;
      const float len2 = glm::dot(r, r);
      job.out_normals[i] = len2 > 1e-30f ? r * (1.0f / std::sqrt(len2)) : glm::vec3(0.0f);
    }
  }
}

// A unit dual quaternion: real part (x, y, z, w) then dual part (x, y, z, w).
struct alignas(32) DualQuat {
  float v[8];
};

DualQuat to_dual_quat(const glm::mat4& m) {
  glm::mat3 r(m);
  // Drop scale so quat_cast sees a rotation.
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(r[c]);
    if (len > 0.0f) r[c] /= len;
  }
  glm::quat q = glm::normalize(glm::quat_cast(r));
  const glm::vec3 t(m[3]);
  const glm::quat d = glm::quat(0.0f, t.x, t.y, t.z) * q * 0.5f;
  return {{q.x, q.y, q.z, q.w, d.x, d.y, d.z, d.w}};
}

void dqs_scalar(const SkinningJob& job, const DualQuat* dq, size_t begin, size_t end) {
  const bool with_normals = !job.normals.empty();
  for (size_t i = begin; i < end; ++i) {
    const glm::u8vec4 j = job.joints[i];
    const glm::vec4 w = job.weights[i];
    const float* q0 = dq[j.x].v;
    float b[8];
    for (int c = 0; c < 8; ++c) b[c] = q0[c] * w.x;
    for (int k = 1; k < 4; ++k) {
      if (w[k] == 0.0f) continue;
      const float* q = dq[j[k]].v;
      const float hemi = q[0] * q0[0] + q[1] * q0[1] + q[2] * q0[2] + q[3] * q0[3];
      const float wk = hemi < 0.0f ? -w[k] : w[k];
      for (int c = 0; c < 8; ++c) b[c] += q[c] * wk;
    }
    const float len2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
    const float inv = len2 > 1e-30f ? 1.0f / std::sqrt(len2) : 0.0f;
    const glm::vec3 rv = glm::vec3(b[0], b[1], b[2]) * inv;
    const float rw = len2 > 1e-30f ? b[3] * inv : 1.0f;
    const glm::vec3 dv = glm::vec3(b[4], b[5], b[6]) * inv;
    const float dw = b[7] * inv;
    const glm::vec3 p = job.positions[i];
    const glm::vec3 t = 2.0f * (rw * dv - dw * rv + glm::cross(rv, dv));
    job.out_positions[i] = p + 2.0f * glm::cross(rv, glm::cross(rv, p) + rw * p) + t;
    if (with_normals) {
      const glm::vec3 n = job.normals[i];
      const glm::vec3 r = n + 2.0f * glm::cross(rv, glm::cross(rv, n) + rw * n);
      const float l2 = glm::dot(r, r);
      job.out_normals[i] = l2 > 1e-30f ? r * (1.0f / std::sqrt(l2)) : glm::vec3(0.0f);
    }
  }
}

// ---- AVX2 + FMA paths ---------------------------------------------------------------
#if MEIHUA_SKIN_X86

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

#define MEIHUA_INLINE_AVX2 __attribute__((target("avx2,fma"), always_inline)) inline

// The blended matrix of one vertex in two 8-wide registers: glm's column-major mat4 as
// columns 0-1 and columns 2-3, so a 4-influence blend is 8 FMAs. Slots 2 and 3 are
// skipped together when both weights are zero: one well-predicted branch, since most
// vertices of a mesh take one or two bones. (A branch per slot mispredicts on meshes
// mixing 1, 2 and 3 influences and was measured slower than no branch at all; a zero
// weight times a valid palette entry adds nothing.)
MEIHUA_INLINE_AVX2 void blend_add(const float* pal, uint8_t j, const float* w, __m256& c01, __m256& c23) {
  const float* m = pal + (static_cast<size_t>(j) << 4);
  const __m256 wk = _mm256_broadcast_ss(w);
  c01 = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m), c01);
  c23 = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m + 8), c23);
}

MEIHUA_INLINE_AVX2 void blend_matrix(const float* pal, const uint8_t* j, const float* w, __m256& c01, __m256& c23) {
  const float* m0 = pal + (static_cast<size_t>(j[0]) << 4);
  const __m256 w0 = _mm256_broadcast_ss(w);
  c01 = _mm256_mul_ps(w0, _mm256_loadu_ps(m0));
  c23 = _mm256_mul_ps(w0, _mm256_loadu_ps(m0 + 8));
  blend_add(pal, j[1], w + 1, c01, c23);
  uint64_t w23;
  std::memcpy(&w23, w + 2, sizeof(w23));
  if (w23 != 0) {
    blend_add(pal, j[2], w + 2, c01, c23);
    blend_add(pal, j[3], w + 3, c01, c23);
  }
}

// M * (v, h) for h = 1 (points) or 0 (vectors), before the final add of the halves:
// [c0 * x + c2 * z | c1 * y + c3 * h]. `v` points at x, y, z of a vec3; 16 bytes are
// read (the 4th lane belongs to the next vertex and is never used).
MEIHUA_INLINE_AVX2 __m256 transform_halves(__m256 c01, __m256 c23, const float* v, __m256 h_hi) {
  const __m256i idx_xy = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
  const __m256 xy = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(_mm_loadu_ps(v)), idx_xy);
  const __m256 zh = _mm256_blend_ps(_mm256_broadcast_ss(v + 2), h_hi, 0xF0);
  return _mm256_fmadd_ps(c23, zh, _mm256_mul_ps(c01, xy));
}

// Per 128-bit lane: r / |r.xyz| (r.xyz = 0 gives 0).
MEIHUA_INLINE_AVX2 __m256 normalize_lanes(__m256 r) {
  const __m256 d = _mm256_max_ps(_mm256_dp_ps(r, r, 0x7F), _mm256_set1_ps(1e-30f));
  __m256 y = _mm256_rsqrt_ps(d);
  // One Newton step: rsqrt's 12 bits become ~23.
  y = _mm256_mul_ps(y, _mm256_fnmadd_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), d), _mm256_mul_ps(y, y), _mm256_set1_ps(1.5f)));
  return _mm256_mul_ps(r, y);
}

// The job's streams as flat pointers for the SIMD loops; the normals are null unless
// kNormals.
struct RawStreams {
  const float* pos;
  const float* nrm;
  const uint8_t* jnt;
  const float* wgt;
  float* out_pos;
  float* out_nrm;
};
template <bool kNormals>
RawStreams raw_streams(const SkinningJob& job) {
  return {&job.positions[0].x, kNormals ? &job.normals[0].x : nullptr, &job.joints[0].x, &job.weights[0].x,
          &job.out_positions[0].x, kNormals ? &job.out_normals[0].x : nullptr};
}

// Two vertices per iteration so the halves of both fold in one add and both normals
// normalise in one go. Outputs are written 16 bytes at a time: the 4th lane spills
// into the next vertex (rewritten right after), which is why the caller keeps the
// last vertex for the scalar loop.
template <bool kNormals>
MEIHUA_TARGET_AVX2 void lbs_avx2(const SkinningJob& job, size_t count) {
  const float* pal = &job.palette[0][0][0];
  const auto [pos, nrm, jnt, wgt, out_pos, out_nrm] = raw_streams<kNormals>(job);
  const __m256 one_hi = _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1);
  const __m256 zero = _mm256_setzero_ps();
  size_t i = 0;
  for (; i + 1 < count; i += 2) {
    __m256 a01, a23, b01, b23;
    blend_matrix(pal, jnt + 4 * i, wgt + 4 * i, a01, a23);
    blend_matrix(pal, jnt + 4 * i + 4, wgt + 4 * i + 4, b01, b23);
    const __m256 pa = transform_halves(a01, a23, pos + 3 * i, one_hi);
    const __m256 pb = transform_halves(b01, b23, pos + 3 * i + 3, one_hi);
    const __m256 p = _mm256_add_ps(_mm256_permute2f128_ps(pa, pb, 0x20), _mm256_permute2f128_ps(pa, pb, 0x31));
    _mm_storeu_ps(out_pos + 3 * i, _mm256_castps256_ps128(p));
    _mm_storeu_ps(out_pos + 3 * i + 3, _mm256_extractf128_ps(p, 1));
    if constexpr (kNormals) {
      const __m256 na = transform_halves(a01, a23, nrm + 3 * i, zero);
      const __m256 nb = transform_halves(b01, b23, nrm + 3 * i + 3, zero);
      const __m256 n = normalize_lanes(
          _mm256_add_ps(_mm256_permute2f128_ps(na, nb, 0x20), _mm256_permute2f128_ps(na, nb, 0x31)));
      _mm_storeu_ps(out_nrm + 3 * i, _mm256_castps256_ps128(n));
      _mm_storeu_ps(out_nrm + 3 * i + 3, _mm256_extractf128_ps(n, 1));
    }
  }
  for (; i < count; ++i) {
    __m256 a01, a23;
    blend_matrix(pal, jnt + 4 * i, wgt + 4 * i, a01, a23);
    const __m256 pa = transform_halves(a01, a23, pos + 3 * i, one_hi);
    _mm_storeu_ps(out_pos + 3 * i, _mm_add_ps(_mm256_castps256_ps128(pa), _mm256_extractf128_ps(pa, 1)));
    if constexpr (kNormals) {
      const __m256 na = transform_halves(a01, a23, nrm + 3 * i, zero);
      const __m256 n = normalize_lanes(_mm256_castps128_ps256(_mm_add_ps(_mm256_castps256_ps128(na), _mm256_extractf128_ps(na, 1))));
      _mm_storeu_ps(out_nrm + 3 * i, _mm256_castps256_ps128(n));
    }
  }
}

// ---- DQS, 8 vertices per iteration ----

// 8 rows of 8 floats to 8 columns.
MEIHUA_INLINE_AVX2 void transpose8(__m256 r[8]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)), u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)), u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0)), u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0)), u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
  r[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
  r[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
  r[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
  r[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
  r[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
  r[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
  r[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
  r[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

// 8 packed vec3 (24 floats) to x, y, z of 8 lanes, and back; exactly 24 floats are
// read or written.
MEIHUA_INLINE_AVX2 void load_soa3(const float* p, __m256& x, __m256& y, __m256& z) {
  const __m256 m03 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p)), _mm_loadu_ps(p + 12), 1);
  const __m256 m14 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p + 4)), _mm_loadu_ps(p + 16), 1);
  const __m256 m25 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p + 8)), _mm_loadu_ps(p + 20), 1);
  const __m256 xy = _mm256_shuffle_ps(m14, m25, _MM_SHUFFLE(2, 1, 3, 2));
  const __m256 yz = _mm256_shuffle_ps(m03, m14, _MM_SHUFFLE(1, 0, 2, 1));
  x = _mm256_shuffle_ps(m03, xy, _MM_SHUFFLE(2, 0, 3, 0));
  y = _mm256_shuffle_ps(yz, xy, _MM_SHUFFLE(3, 1, 2, 0));
  z = _mm256_shuffle_ps(yz, m25, _MM_SHUFFLE(3, 0, 3, 1));
}

MEIHUA_INLINE_AVX2 void store_soa3(float* p, __m256 x, __m256 y, __m256 z) {
  const __m256 rxy = _mm256_shuffle_ps(x, y, _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 ryz = _mm256_shuffle_ps(y, z, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 rzx = _mm256_shuffle_ps(z, x, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256 r03 = _mm256_shuffle_ps(rxy, rzx, _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 r14 = _mm256_shuffle_ps(ryz, rxy, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256 r25 = _mm256_shuffle_ps(rzx, ryz, _MM_SHUFFLE(3, 1, 3, 1));
  _mm_storeu_ps(p, _mm256_castps256_ps128(r03));
  _mm_storeu_ps(p + 4, _mm256_castps256_ps128(r14));
  _mm_storeu_ps(p + 8, _mm256_castps256_ps128(r25));
  _mm_storeu_ps(p + 12, _mm256_extractf128_ps(r03, 1));
  _mm_storeu_ps(p + 16, _mm256_extractf128_ps(r14, 1));
  _mm_storeu_ps(p + 20, _mm256_extractf128_ps(r25, 1));
}

// Rotates v by the unit quaternion (r, rw): v + 2 r x (r x v + rw v).
MEIHUA_INLINE_AVX2 void rotate_soa(const __m256 r[3], __m256 rw, __m256& x, __m256& y, __m256& z) {
  const __m256 cx = _mm256_fmadd_ps(rw, x, _mm256_fmsub_ps(r[1], z, _mm256_mul_ps(r[2], y)));
  const __m256 cy = _mm256_fmadd_ps(rw, y, _mm256_fmsub_ps(r[2], x, _mm256_mul_ps(r[0], z)));
  const __m256 cz = _mm256_fmadd_ps(rw, z, _mm256_fmsub_ps(r[0], y, _mm256_mul_ps(r[1], x)));
  const __m256 two = _mm256_set1_ps(2.0f);
  x = _mm256_fmadd_ps(two, _mm256_fmsub_ps(r[1], cz, _mm256_mul_ps(r[2], cy)), x);
  y = _mm256_fmadd_ps(two, _mm256_fmsub_ps(r[2], cx, _mm256_mul_ps(r[0], cz)), y);
  z = _mm256_fmadd_ps(two, _mm256_fmsub_ps(r[0], cy, _mm256_mul_ps(r[1], cx)), z);
}

// The blended dual quaternions of 8 vertices, straight into SoA: b[c] = component c
// (real xyzw, dual xyzw) of the 8 blends. Per influence slot the 8 dual quaternions
// are loaded and transposed, the antipodality sign comes from an 8-wide dot with slot
// 0, and the blend is 8 FMAs; slots 2-3 are skipped when all 8 vertices leave them 0.
MEIHUA_INLINE_AVX2 void dq_blend_soa(const DualQuat* dq, const uint8_t* j, const float* w, __m256 b[8]) {
  // Weights of the 8 vertices: rows (v, v+4) then a 4x4 transpose per lane.
  __m256 wr[4];
  for (int v = 0; v < 4; ++v) {
    wr[v] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(w + 4 * v)), _mm_loadu_ps(w + 4 * (v + 4)), 1);
  }
  const __m256 t0 = _mm256_unpacklo_ps(wr[0], wr[1]), t1 = _mm256_unpackhi_ps(wr[0], wr[1]);
  const __m256 t2 = _mm256_unpacklo_ps(wr[2], wr[3]), t3 = _mm256_unpackhi_ps(wr[2], wr[3]);
  const __m256 ws[4] = {_mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2)),
                        _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)), _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2))};
  const __m256 sign_bit = _mm256_set1_ps(-0.0f);
  __m256 q0[8];
  for (int v = 0; v < 8; ++v) q0[v] = _mm256_load_ps(dq[j[4 * v]].v);
  transpose8(q0);
  for (int c = 0; c < 8; ++c) b[c] = _mm256_mul_ps(ws[0], q0[c]);
  const __m256i w23 = _mm256_castps_si256(_mm256_or_ps(ws[2], ws[3]));
  const int last = _mm256_testz_si256(w23, w23) ? 2 : 4;
  for (int k = 1; k < last; ++k) {
    __m256 q[8];
    for (int v = 0; v < 8; ++v) q[v] = _mm256_load_ps(dq[j[4 * v + k]].v);
    transpose8(q);
    const __m256 hemi = _mm256_fmadd_ps(q[0], q0[0], _mm256_fmadd_ps(q[1], q0[1], _mm256_fmadd_ps(q[2], q0[2], _mm256_mul_ps(q[3], q0[3]))));
    const __m256 wk = _mm256_xor_ps(ws[k], _mm256_and_ps(hemi, sign_bit));
    for (int c = 0; c < 8; ++c) b[c] = _mm256_fmadd_ps(wk, q[c], b[c]);
  }
}

template <bool kNormals>
MEIHUA_TARGET_AVX2 size_t dqs_avx2(const SkinningJob& job, const DualQuat* dq) {
  const size_t blocks = job.positions.size() / 8;
  const auto [pos, nrm, jnt, wgt, out_pos, out_nrm] = raw_streams<kNormals>(job);
  const __m256 tiny = _mm256_set1_ps(1e-30f);
  const __m256 one = _mm256_set1_ps(1.0f);
  for (size_t blk = 0; blk < blocks; ++blk) {
    const size_t i0 = blk * 8;
    __m256 b[8];
    dq_blend_soa(dq, jnt + 4 * i0, wgt + 4 * i0, b);
    const __m256 len2 = _mm256_fmadd_ps(b[0], b[0], _mm256_fmadd_ps(b[1], b[1], _mm256_fmadd_ps(b[2], b[2], _mm256_mul_ps(b[3], b[3]))));
    const __m256 valid = _mm256_cmp_ps(len2, tiny, _CMP_GT_OQ);
    // 1 / sqrt exactly (as the scalar path), 0 for a vanishing blend.
    const __m256 inv = _mm256_and_ps(valid, _mm256_div_ps(one, _mm256_sqrt_ps(len2)));
    const __m256 r[3] = {_mm256_mul_ps(b[0], inv), _mm256_mul_ps(b[1], inv), _mm256_mul_ps(b[2], inv)};
    const __m256 rw = _mm256_blendv_ps(one, _mm256_mul_ps(b[3], inv), valid);
    const __m256 d[3] = {_mm256_mul_ps(b[4], inv), _mm256_mul_ps(b[5], inv), _mm256_mul_ps(b[6], inv)};
    const __m256 dw = _mm256_mul_ps(b[7], inv);
    // t = 2 (rw d - dw r + r x d)
    const __m256 two = _mm256_set1_ps(2.0f);
    const __m256 tx = _mm256_mul_ps(two, _mm256_fmadd_ps(rw, d[0], _mm256_fmsub_ps(r[1], d[2], _mm256_fmadd_ps(r[2], d[1], _mm256_mul_ps(dw, r[0])))));
    const __m256 ty = _mm256_mul_ps(two, _mm256_fmadd_ps(rw, d[1], _mm256_fmsub_ps(r[2], d[0], _mm256_fmadd_ps(r[0], d[2], _mm256_mul_ps(dw, r[1])))));
    const __m256 tz = _mm256_mul_ps(two, _mm256_fmadd_ps(rw, d[2], _mm256_fmsub_ps(r[0], d[1], _mm256_fmadd_ps(r[1], d[0], _mm256_mul_ps(dw, r[2])))));
    __m256 x, y, z;
    load_soa3(pos + 3 * i0, x, y, z);
    rotate_soa(r, rw, x, y, z);
    store_soa3(out_pos + 3 * i0, _mm256_add_ps(x, tx), _mm256_add_ps(y, ty), _mm256_add_ps(z, tz));
    if constexpr (kNormals) {
      load_soa3(nrm + 3 * i0, x, y, z);
      rotate_soa(r, rw, x, y, z);
      const __m256 n2 = _mm256_fmadd_ps(x, x, _mm256_fmadd_ps(y, y, _mm256_mul_ps(z, z)));
      const __m256 ninv = _mm256_and_ps(_mm256_cmp_ps(n2, tiny, _CMP_GT_OQ), _mm256_div_ps(one, _mm256_sqrt_ps(n2)));
      store_soa3(out_nrm + 3 * i0, _mm256_mul_ps(x, ninv), _mm256_mul_ps(y, ninv), _mm256_mul_ps(z, ninv));
    }
  }
  return blocks * 8;
}

#endif

void lbs(const SkinningJob& job) {
  const size_t n = job.positions.size();
#if MEIHUA_SKIN_X86
  if (job.path == SkinningPath::fastest && n > 1 && cpu_has_avx2()) {
    if (job.normals.empty()) {
      lbs_avx2<false>(job, n - 1);
    } else {
      lbs_avx2<true>(job, n - 1);
    }
    lbs_scalar(job, n - 1, n);
    return;
  }
#endif
  lbs_scalar(job, 0, n);
}

void dqs(const SkinningJob& job) {
  std::array<DualQuat, kMaxJoints> dq;
  for (size_t j = 0; j < job.palette.size(); ++j) dq[j] = to_dual_quat(job.palette[j]);
  size_t done = 0;
#if MEIHUA_SKIN_X86
  if (job.path == SkinningPath::fastest && cpu_has_avx2()) {
    done = job.normals.empty() ? dqs_avx2<false>(job, dq.data()) : dqs_avx2<true>(job, dq.data());
  }
#endif
  dqs_scalar(job, dq.data(), done, job.positions.size());
}

template <typename A, typename B>
bool overlaps(std::span<A> a, std::span<B> b) {
  if (a.empty() || b.empty()) return false;
  const auto* a0 = reinterpret_cast<const unsigned char*>(a.data());
  const auto* b0 = reinterpret_cast<const unsigned char*>(b.data());
  return a0 < b0 + b.size_bytes() && b0 < a0 + a.size_bytes();
}

}  // namespace

bool skinning_has_simd() {
#if MEIHUA_SKIN_X86
  return cpu_has_avx2();
#else
  return false;
#endif
}

bool SkinningPaletteJob::validate() const {
  return !model.empty() && inverse_bind.size() == model.size() && palette.size() >= model.size();
}

bool SkinningPaletteJob::run() const {
  if (!validate()) return false;
  for (size_t j = 0; j < model.size(); ++j) palette[j] = model[j] * inverse_bind[j];
  return true;
}

bool SkinningJob::validate() const {
  const size_t n = positions.size();
  if (palette.empty() || palette.size() > kMaxJoints) return false;
  if (method != SkinningMethod::lbs && method != SkinningMethod::dqs) return false;
  if (joints.size() != n || weights.size() != n || out_positions.size() < n) return false;
  if (!normals.empty() && (normals.size() != n || out_normals.size() < n)) return false;
  if (overlaps(out_positions.first(std::min(out_positions.size(), n)), positions) ||
      overlaps(out_positions, normals) || overlaps(out_positions, joints) || overlaps(out_positions, weights) ||
      overlaps(out_positions, palette)) {
    return false;
  }
  if (!normals.empty()) {
    const auto out_n = out_normals.first(n);
    if (overlaps(out_n, positions) || overlaps(out_n, normals) || overlaps(out_n, joints) ||
        overlaps(out_n, weights) || overlaps(out_n, palette) || overlaps(out_n, out_positions.first(n))) {
      return false;
    }
  }
  // Every slot must address the palette, even under a zero weight, so the contract does
  // not depend on the weights. A max over bytes vectorises, so the scan is a small part of a pass.
  if (joints.empty()) return true;
  const uint8_t* bytes = &joints.data()->x;
  const size_t count = joints.size() * 4;
  uint8_t max_index = 0;
  for (size_t k = 0; k < count; ++k) max_index = std::max(max_index, bytes[k]);
  return max_index < palette.size();
}

bool SkinningJob::run() const {
  if (!validate()) return false;
  if (positions.empty()) return true;
  if (method == SkinningMethod::lbs) {
    lbs(*this);
  } else {
    dqs(*this);
  }
  return true;
}

}  // namespace meihua
