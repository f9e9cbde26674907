// Highway compiles this file once per SIMD target: foreach_target.h includes it again for each. SSSE3 is left
// out: SimdTarget has no such level (a CPU without SSE4 runs the portable baseline).
#define HWY_DISABLED_TARGETS HWY_SSSE3
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marionette/skinning/skinning_kernels.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

#include "marionette/skinning/skinning_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace marionette::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using BlockJoints = std::array<std::uint16_t, PackedSkin::kBlock>;
// A group: the N vertices of a block that one vector holds (1 for the portable baseline, HWY_SCALAR).
constexpr std::size_t N = hn::MaxLanes(D());
static_assert(PackedSkin::kBlock % N == 0 && (N <= 8 || N == 16));

// One 3-vector per vertex of the group.
struct Vec3 {
  V x, y, z;
};

HWY_INLINE Vec3 Load3(const FloatLanes* attribute, std::size_t lane) {
  const D d;
  return {hn::Load(d, attribute[0].lanes.data() + lane), hn::Load(d, attribute[1].lanes.data() + lane),
          hn::Load(d, attribute[2].lanes.data() + lane)};
}

// x y z interleaved, as Eigen::Vector3f arrays hold them; `count` vertices of the group.
HWY_INLINE void Store3(const Vec3& v, float* out, std::size_t count) {
  const D d;
  if (count == N) return hn::StoreInterleaved3(v.x, v.y, v.z, d, out);
  HWY_ALIGN float group[3 * N];
  hn::StoreInterleaved3(v.x, v.y, v.z, d, group);
  std::memcpy(out, group, 3 * count * sizeof(float));
}

HWY_INLINE Vec3 Scale(V s, const Vec3& a) { return {hn::Mul(s, a.x), hn::Mul(s, a.y), hn::Mul(s, a.z)}; }
// s a + b
HWY_INLINE Vec3 MulAdd(V s, const Vec3& a, const Vec3& b) {
  return {hn::MulAdd(s, a.x, b.x), hn::MulAdd(s, a.y, b.y), hn::MulAdd(s, a.z, b.z)};
}
// b - s a
HWY_INLINE Vec3 NegMulAdd(V s, const Vec3& a, const Vec3& b) {
  return {hn::NegMulAdd(s, a.x, b.x), hn::NegMulAdd(s, a.y, b.y), hn::NegMulAdd(s, a.z, b.z)};
}
HWY_INLINE Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {hn::MulSub(a.y, b.z, hn::Mul(a.z, b.y)), hn::MulSub(a.z, b.x, hn::Mul(a.x, b.z)),
          hn::MulSub(a.x, b.y, hn::Mul(a.y, b.x))};
}
// c + a x b
HWY_INLINE Vec3 CrossAdd(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {hn::MulAdd(a.y, b.z, hn::NegMulAdd(a.z, b.y, c.x)), hn::MulAdd(a.z, b.x, hn::NegMulAdd(a.x, b.z, c.y)),
          hn::MulAdd(a.x, b.y, hn::NegMulAdd(a.y, b.x, c.z))};
}

// The hardware estimates (12 or 14 bits) refined by one Newton step to about 24 bits.
HWY_INLINE V ReciprocalSqrt(V x) {
  const D d;
  const V r = hn::ApproximateReciprocalSqrt(x);
  return hn::Mul(r, hn::NegMulAdd(hn::Mul(hn::Set(d, 0.5f), x), hn::Mul(r, r), hn::Set(d, 1.5f)));
}
HWY_INLINE V Reciprocal(V x) {
  const D d;
  const V r = hn::ApproximateReciprocal(x);
  return hn::Mul(r, hn::NegMulAdd(x, r, hn::Set(d, 2.0f)));
}

// A zero vector (a collapsed blend) stays zero.
HWY_INLINE Vec3 Normalize(const Vec3& n) {
  const D d;
  const V length2 = hn::MulAdd(n.x, n.x, hn::MulAdd(n.y, n.y, hn::Mul(n.z, n.z)));
  return Scale(ReciprocalSqrt(hn::Max(length2, hn::Set(d, 1e-30f))), n);
}

// v holds N records of R floats laid end to end; afterwards v[e] holds float e of every record. Each round
// splits the sequence into its even and its odd floats (log2 R rounds of R / 2 two-vector shuffles each).
// With one lane (HWY_SCALAR, which lacks the shuffles: hence the unqualified calls in a template, looked up
// only where instantiated) there is nothing to do.
template <class Vector, std::size_t R>
HWY_INLINE void Deinterleave(Vector (&v)[R]) {
  if constexpr (N > 1) {
    const hn::DFromV<Vector> d;
    for (std::size_t round = 1; round < R; round *= 2) {
      Vector split[R];
      for (std::size_t i = 0; i < R / 2; ++i) {
        split[i] = ConcatEven(d, v[2 * i + 1], v[2 * i]);
        split[i + R / 2] = ConcatOdd(d, v[2 * i + 1], v[2 * i]);
      }
      for (std::size_t i = 0; i < R; ++i) v[i] = split[i];
    }
  }
}

// Four 4-vectors, one per row, in each 128-bit block of `rows`; afterwards out[c] holds component c of the
// four, block by block (kComponents of them: 3 leaves out the padding). 7 or 8 in-block shuffles: on SSE4 and
// AVX2 cheaper than Deinterleave's rounds, whose AVX2 ConcatEven/ConcatOdd cross blocks.
template <std::size_t kComponents, class Vector>
HWY_INLINE void Transpose4(const Vector (&rows)[4], Vector* out) {
  const hn::DFromV<Vector> d;
  const hn::Repartition<double, decltype(d)> dd;
  const auto pairs = [&](Vector a, Vector b, bool upper) {  // a0 b0 c0 d0 from a0 b0 a1 b1 and c0 d0 c1 d1
    return BitCast(d, upper ? InterleaveUpper(dd, BitCast(dd, a), BitCast(dd, b))
                            : InterleaveLower(dd, BitCast(dd, a), BitCast(dd, b)));
  };
  const Vector low01 = InterleaveLower(d, rows[0], rows[1]), low23 = InterleaveLower(d, rows[2], rows[3]);
  const Vector high01 = InterleaveUpper(d, rows[0], rows[1]), high23 = InterleaveUpper(d, rows[2], rows[3]);
  out[0] = pairs(low01, low23, false);
  out[1] = pairs(low01, low23, true);
  out[2] = pairs(high01, high23, false);
  if constexpr (kComponents == 4) out[3] = pairs(high01, high23, true);
}

// [A | t] per vertex of the group, in column order.
struct Matrix34 {
  Vec3 c0, c1, c2, t;
};

// m: the group's matrices, vertex after vertex, kMatrixParts vectors each (the floats of a matrix row by row,
// as SkinningJob packs them); returns them entry by entry.
constexpr std::size_t kMatrixParts = (12 + N - 1) / N;
template <class Vector>
HWY_INLINE Matrix34 TransposeMatrices(Vector (&m)[16]) {
  Vector entry[3][4];  // entry[r][c] = A(r, c), column 3 the translation
  if constexpr (N == 4 || N == 8) {
    // Four rows r, one per block: SSE4 holds vertex v's row r; AVX2 vertex v's in its low block and vertex
    // v + 4's in its high one ([r0 | r1] and [r2 | padding] per vertex before).
    for (std::size_t r = 0; r < 3; ++r) {
      Vector rows[4];
      for (std::size_t v = 0; v < 4; ++v) {
        if constexpr (N == 4) {
          rows[v] = m[3 * v + r];
        } else {
          const hn::DFromV<Vector> d;
          const Vector low = m[2 * v + r / 2], high = m[2 * (v + 4) + r / 2];
          rows[v] = r == 1 ? ConcatUpperUpper(d, high, low) : ConcatLowerLower(d, high, low);
        }
      }
      Transpose4<4>(rows, entry[r]);
    }
  } else {
    Deinterleave(m);  // m[e]: float e of every matrix
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 4; ++c) entry[r][c] = m[4 * r + c];
  }
  const auto column = [&](std::size_t c) { return Vec3{entry[0][c], entry[1][c], entry[2][c]}; };
  return {column(0), column(1), column(2), column(3)};
}

// How many influences a kernel is compiled for each count up to (unrolled); above it, one kernel loops over
// the count it is given (K = 0). Every count compiled separately made 3 modes x 16 counts x 5 targets of
// inlined kernels, which took an AddressSanitizer build over ten CPU minutes for this file alone.
constexpr int kUnrolledInfluences = 8;

// sum_k w_k M_jk for each vertex of the group: the blend is a vector operation per influence on each part of
// a joint's matrix, and the transpose after it puts each entry in a vector of its own. K influences, or
// `influences` when K is 0.
template <int K>
HWY_INLINE Matrix34 BlendMatrices(const FloatLanes* palette, const FloatLanes* weights, const BlockJoints* joints,
                                  std::size_t lane, int influences) {
  const int count = K > 0 ? K : influences;
  const D d;
  V m[16];
  HWY_UNROLL(16)
  for (std::size_t v = 0; v < N; ++v) {
    for (std::size_t part = 0; part < kMatrixParts; ++part) {
      V sum = hn::Mul(hn::Set(d, weights[0].lanes[lane + v]),
                      hn::Load(d, palette[joints[0][lane + v]].lanes.data() + part * N));
      for (int k = 1; k < count; ++k)
        sum = hn::MulAdd(hn::Set(d, weights[k].lanes[lane + v]),
                         hn::Load(d, palette[joints[k][lane + v]].lanes.data() + part * N), sum);
      m[v * kMatrixParts + part] = sum;
    }
  }
  return TransposeMatrices(m);
}

HWY_INLINE Vec3 Linear(const Matrix34& m, const Vec3& p) {
  return MulAdd(p.x, m.c0, MulAdd(p.y, m.c1, Scale(p.z, m.c2)));
}
HWY_INLINE Vec3 Affine(const Matrix34& m, const Vec3& p) {
  return MulAdd(p.x, m.c0, MulAdd(p.y, m.c1, MulAdd(p.z, m.c2, m.t)));
}
// cof(A) n = n.x (c1 x c2) + n.y (c2 x c0) + n.z (c0 x c1) = c1 x (n.x c2 - n.z c0) + (n.y c2) x c0.
HWY_INLINE Vec3 CofactorTimes(const Matrix34& m, const Vec3& n) {
  return CrossAdd(Scale(n.y, m.c2), m.c0, Cross(m.c1, NegMulAdd(n.z, m.c0, Scale(n.x, m.c2))));
}

// A blend of dual quaternions r + e d, per vertex of the group.
struct DualQuat {
  Vec3 rv;
  V rw;
  Vec3 dv;
  V dw;
};

// A dual quaternion's 8 floats in vectors of at most 8 lanes: one (AVX2; AVX-512 at half width), two (SSE4)
// or eight (the portable baseline).
constexpr std::size_t kRecordLanes = N < 8 ? N : 8;
constexpr std::size_t kRecordParts = 8 / kRecordLanes;
using DR = hn::CappedTag<float, kRecordLanes>;
using VR = hn::Vec<DR>;

// b: the group's blended dual quaternions, vertex after vertex, kRecordParts vectors each; q[c] gets float c
// of every vertex. SSE4 and AVX2 by Transpose4 (AVX2's rows from the records of vertices v and v + 4),
// AVX-512 by Deinterleave, two records to a vector.
template <class Vector>
HWY_INLINE void TransposeRecords(const VR (&b)[N * kRecordParts], Vector (&q)[8]) {
  const hn::DFromV<Vector> d;
  if constexpr (N == 4 || N == 8) {
    Vector real[4], dual[4];
    for (std::size_t v = 0; v < 4; ++v) {
      if constexpr (N == 4) {
        real[v] = b[2 * v];
        dual[v] = b[2 * v + 1];
      } else {
        real[v] = ConcatLowerLower(d, b[v + 4], b[v]);
        dual[v] = ConcatUpperUpper(d, b[v + 4], b[v]);
      }
    }
    Transpose4<4>(real, q);
    Transpose4<4>(dual, q + 4);
  } else if constexpr (N == 16) {
    for (std::size_t i = 0; i < 8; ++i) q[i] = Combine(d, b[2 * i + 1], b[2 * i]);
    Deinterleave(q);
  } else {
    for (std::size_t c = 0; c < 8; ++c) q[c] = b[c];
  }
}

using BlockPairs = std::array<std::uint32_t, PackedSkin::kBlock>;

// sum_k w_k q_k for each vertex of the group, each q_k on the side of the first's real part: the pair's
// record is the negated one where it is not (SkinningJob decides per joint pair and pose). As BlendMatrices
// does, a vector operation per influence on each part of a record, then one transpose. K influences, or
// `influences` when K is 0.
template <int K>
HWY_INLINE DualQuat BlendDualQuaternions(const SkinningKernel& kernel, const FloatLanes* weights,
                                         const BlockJoints* joints, const BlockPairs* pairs, std::size_t lane,
                                         int influences) {
  const int count = K > 0 ? K : influences;
  const DR dr;
  VR b[N * kRecordParts];
  HWY_UNROLL(16)
  for (std::size_t v = 0; v < N; ++v) {
    const float* first = kernel.dual_quaternions[joints[0][lane + v]].lanes.data();
    const VR w0 = hn::Set(dr, weights[0].lanes[lane + v]);
    for (std::size_t part = 0; part < kRecordParts; ++part)
      b[v * kRecordParts + part] = hn::Mul(w0, hn::Load(dr, first + part * kRecordLanes));
    for (int k = 1; k < count; ++k) {
      const float* record = kernel.dual_quaternions[kernel.pair_records[pairs[k - 1][lane + v]]].lanes.data();
      const VR w = hn::Set(dr, weights[k].lanes[lane + v]);
      for (std::size_t part = 0; part < kRecordParts; ++part)
        b[v * kRecordParts + part] =
            hn::MulAdd(w, hn::Load(dr, record + part * kRecordLanes), b[v * kRecordParts + part]);
    }
  }
  V q[8];
  TransposeRecords(b, q);
  return {{q[0], q[1], q[2]}, q[3], {q[4], q[5], q[6]}, q[7]};
}

// Both read the blend q as q / |r| without normalising it: s = 2 / |r|^2.
// Rotation: p + s rv x (rv x p + rw p). Translation: the vector part of 2 d r* / |r|^2, that is
// s (rw dv - dw rv + rv x dv).
HWY_INLINE Vec3 RotateVector(const DualQuat& q, V s, const Vec3& n) {
  return MulAdd(s, Cross(q.rv, MulAdd(q.rw, n, Cross(q.rv, n))), n);
}
HWY_INLINE Vec3 TransformPoint(const DualQuat& q, V s, const Vec3& p) {
  const Vec3 u = MulAdd(q.rw, p, Cross(q.rv, p));
  const Vec3 t = CrossAdd(q.rv, q.dv, NegMulAdd(q.dw, q.rv, Scale(q.rw, q.dv)));
  return MulAdd(s, CrossAdd(q.rv, u, t), p);
}

// What a group's joints give it: the blended matrix (Linear, the stretch phase), the blended dual quaternion.
template <KernelMode kMode>
struct Blend;
template <>
struct Blend<KernelMode::Linear> {
  Matrix34 matrix;
};
template <>
struct Blend<KernelMode::DualQuaternion> {
  DualQuat dual;
};
template <>
struct Blend<KernelMode::DualQuaternionWithStretch> {
  Matrix34 matrix;
  DualQuat dual;
};

// Group g: vertices [g N, g N + N), in block g N / 16.
template <KernelMode kMode, int K>
HWY_INLINE Blend<kMode> BlendGroup(const SkinningKernel& kernel, std::size_t group) {
  const std::size_t block = group * N / PackedSkin::kBlock, lane = group * N % PackedSkin::kBlock;
  const FloatLanes* weights = kernel.skin->attributes(block) + 6;
  const BlockJoints* joints = kernel.skin->joints(block);
  const int influences = kernel.skin->influences();
  Blend<kMode> b;
  if constexpr (kMode != KernelMode::DualQuaternion)
    b.matrix = BlendMatrices<K>(kernel.matrices, weights, joints, lane, influences);
  if constexpr (kMode != KernelMode::Linear)
    b.dual = BlendDualQuaternions<K>(kernel, weights, joints, kernel.skin->pairs(block), lane, influences);
  return b;
}

template <KernelMode kMode>
HWY_INLINE void SkinGroup(const SkinningKernel& kernel, std::size_t group, const Blend<kMode>& b) {
  const D d;
  const std::size_t block = group * N / PackedSkin::kBlock, lane = group * N % PackedSkin::kBlock;
  const FloatLanes* attributes = kernel.skin->attributes(block);
  Vec3 p = Load3(attributes, lane);
  Vec3 n = Load3(attributes + 3, lane);
  if constexpr (kMode == KernelMode::Linear) {
    p = Affine(b.matrix, p);
    n = Normalize(CofactorTimes(b.matrix, n));
  } else {
    if constexpr (kMode == KernelMode::DualQuaternionWithStretch) {
      p = Linear(b.matrix, p);
      n = CofactorTimes(b.matrix, n);
    }
    const DualQuat& q = b.dual;
    const V r2 =
        hn::MulAdd(q.rw, q.rw, hn::MulAdd(q.rv.x, q.rv.x, hn::MulAdd(q.rv.y, q.rv.y, hn::Mul(q.rv.z, q.rv.z))));
    const V s = hn::Mul(hn::Set(d, 2.0f), Reciprocal(r2));
    p = TransformPoint(q, s, p);
    n = RotateVector(q, s, n);
    if constexpr (kMode == KernelMode::DualQuaternionWithStretch) n = Normalize(n);
  }
  const std::size_t first = group * N;
  const std::size_t count = std::min(N, kernel.skin->vertex_count() - first);
  Store3(p, kernel.positions + 3 * first, count);
  Store3(n, kernel.normals + 3 * first, count);
}

template <KernelMode kMode, int K>
HWY_NOINLINE void SkinRange(const SkinningKernel& kernel, std::size_t begin, std::size_t end) {
  constexpr std::size_t kGroupsPerBlock = PackedSkin::kBlock / N;
  const std::size_t first = begin * kGroupsPerBlock;
  const std::size_t last = std::min(end * kGroupsPerBlock, (kernel.skin->vertex_count() + N - 1) / N);
  if (first >= last) return;
  // Software pipelining: the next group's blend comes before this group's transform in program order, so the
  // core has independent work (loads, FMAs, shuffles) while the transform's long dependency chains run.
  Blend<kMode> next = BlendGroup<kMode, K>(kernel, first);
  for (std::size_t group = first; group < last; ++group) {
    const Blend<kMode> current = next;
    if (group + 1 < last) next = BlendGroup<kMode, K>(kernel, group + 1);
    SkinGroup<kMode>(kernel, group, current);
  }
}

using Range = void (*)(const SkinningKernel&, std::size_t, std::size_t);

// Entry k - 1 for k influences up to kUnrolledInfluences, then the one that loops over the count.
template <KernelMode kMode, std::size_t... I>
constexpr std::array<Range, kUnrolledInfluences + 1> RangesByInfluences(std::index_sequence<I...>) {
  return {&SkinRange<kMode, static_cast<int>(I + 1)>..., &SkinRange<kMode, 0>};
}

void SkinBlocks(const SkinningKernel& kernel, std::size_t begin, std::size_t end) {
  using Indices = std::make_index_sequence<kUnrolledInfluences>;
  static constexpr std::array<std::array<Range, kUnrolledInfluences + 1>, 3> kRanges = {
      RangesByInfluences<KernelMode::Linear>(Indices{}), RangesByInfluences<KernelMode::DualQuaternion>(Indices{}),
      RangesByInfluences<KernelMode::DualQuaternionWithStretch>(Indices{})};
  const int influences = std::min(kernel.skin->influences(), kUnrolledInfluences + 1);
  kRanges[static_cast<std::size_t>(kernel.mode)][static_cast<std::size_t>(influences - 1)](kernel, begin, end);
}

}  // namespace marionette::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marionette::detail {

HWY_EXPORT(SkinBlocks);

void skin_blocks(const SkinningKernel& kernel, std::size_t begin, std::size_t end) {
  HWY_DYNAMIC_DISPATCH(SkinBlocks)(kernel, begin, end);
}

}  // namespace marionette::detail
#endif
