#include "marionette/skinning/skinning_job.hpp"

#include <map>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "marionette/platform/simd_target.hpp"
#include "marionette/skinning/dual_quaternion.hpp"
#include "marionette/skinning/skinning_kernels.hpp"

namespace marionette {
namespace {

// At least 8192 vertices (about 25 us) per thread: less is not worth waking one for.
constexpr std::size_t kMinBlocksPerThread = 512;

// Row by row, 12 floats: SSE4 blends three vectors per joint, AVX2 one and a half.
FloatLanes pack(const Eigen::Matrix<double, 3, 4>& m) {
  FloatLanes out;
  Eigen::Map<Eigen::Matrix<float, 3, 4, Eigen::RowMajor>>(out.lanes.data()) = m.cast<float>();
  return out;
}

FloatLanes pack_stretch(const Eigen::Matrix3d& s) {
  Eigen::Matrix<double, 3, 4> m;
  m << s, Eigen::Vector3d::Zero();
  return pack(m);
}

FloatLanes pack(const DualQuaternion& q) {
  FloatLanes out;
  Eigen::Map<Eigen::Vector4f>(out.lanes.data()) = q.real.coeffs().cast<float>();  // x y z w
  Eigen::Map<Eigen::Vector4f>(out.lanes.data() + 4) = q.dual.coeffs().cast<float>();
  return out;
}

// Starting an arena costs about 20 us, a fifth of skinning 100 000 vertices on two threads: one per thread
// count, kept (never destroyed, so that no exit-time order matters).
tbb::task_arena& arena(int threads) {
  static std::mutex mutex;
  static auto* arenas = new std::map<int, tbb::task_arena>;
  const std::lock_guard lock(mutex);
  return arenas->try_emplace(threads, threads).first->second;
}

}  // namespace

bool SkinningMatricesJob::validate() const {
  return model.size() == inverse_bind.size() && output.size() == model.size();
}

bool SkinningMatricesJob::run() const {
  if (!validate()) return false;
  for (std::size_t i = 0; i < model.size(); ++i) output[i] = model[i] * inverse_bind[i];
  return true;
}

bool SkinningJob::validate() const {
  return skin != nullptr && matrices.size() == skin->joint_count() && positions.size() == skin->vertex_count() &&
         normals.size() == skin->vertex_count() && threads >= 1;
}

bool SkinningJob::run() const {
  if (!validate()) return false;
  if (skin->vertex_count() == 0) return true;
  simd_target();  // MARIONETTE_SIMD takes effect before the first dispatch, on this thread
  detail::SkinningKernel kernel;
  kernel.skin = skin;
  kernel.positions = positions.data()->data();
  kernel.normals = normals.data()->data();
  std::vector<FloatLanes> matrix_palette;
  std::vector<FloatLanes> dual_quaternion_palette;
  std::vector<std::uint32_t> pair_records;
  matrix_palette.reserve(matrices.size());
  dual_quaternion_palette.reserve(2 * matrices.size());
  if (method == SkinningMethod::Linear) {
    kernel.mode = detail::KernelMode::Linear;
    for (const Transform& m : matrices) matrix_palette.push_back(pack(m.matrix()));
  } else {
    std::vector<RigidAndStretch> joints;
    bool rigid = true;
    for (const Transform& m : matrices) {
      joints.push_back(rigid_and_stretch(m));
      rigid = rigid && is_rigid(m);
    }
    // One joint with scale or shear sends every vertex through the stretch phase.
    kernel.mode = rigid ? detail::KernelMode::DualQuaternion : detail::KernelMode::DualQuaternionWithStretch;
    for (const RigidAndStretch& joint : joints) {
      dual_quaternion_palette.push_back(pack(joint.rigid));
      if (!rigid) matrix_palette.push_back(pack_stretch(joint.stretch));
    }
    // Then each negated, for the pairs whose second joint lies in the other hemisphere from the first: the
    // kernels blend whole records without testing signs, and the test is the reference's, in double.
    for (std::size_t j = 0; j < joints.size(); ++j) {
      FloatLanes negated = dual_quaternion_palette[j];
      for (float& x : negated.lanes) x = -x;
      dual_quaternion_palette.push_back(negated);
    }
    pair_records.reserve(skin->joint_pairs().size());
    for (const auto& [first, other] : skin->joint_pairs()) {
      const bool flip = joints[other].rigid.real.dot(joints[first].rigid.real) < 0.0;
      pair_records.push_back(static_cast<std::uint32_t>(other + (flip ? joints.size() : 0)));
    }
  }
  kernel.matrices = matrix_palette.data();
  kernel.dual_quaternions = dual_quaternion_palette.data();
  kernel.pair_records = pair_records.data();

  const std::size_t blocks = skin->block_count();
  if (threads == 1 || blocks < 2 * kMinBlocksPerThread) {
    detail::skin_blocks(kernel, 0, blocks);
    return true;
  }
  arena(threads).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, kMinBlocksPerThread),
        [&](const tbb::blocked_range<std::size_t>& r) { detail::skin_blocks(kernel, r.begin(), r.end()); },
        tbb::static_partitioner());  // blocks cost the same: one range per thread, nothing to steal
  });
  return true;
}

}  // namespace marionette
