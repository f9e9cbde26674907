// Compiled once per instruction set; PLAIN_SKINNING_FUNCTION names this build's entry point.
#include "plain_skinning.hpp"

#include <Eigen/Geometry>

namespace marionette::bench {

[[gnu::visibility("default")]] void PLAIN_SKINNING_FUNCTION(const PlainSkin& skin) {
  using Matrix34 = Eigen::Matrix<float, 3, 4>;
  for (std::size_t v = 0; v < skin.vertices; ++v) {
    const std::uint16_t* joints = skin.joints + v * skin.influences;
    const float* weights = skin.weights + v * skin.influences;
    Matrix34 blend = weights[0] * Eigen::Map<const Matrix34>(skin.matrices + 12 * joints[0]);
    for (int k = 1; k < skin.influences; ++k)
      blend += weights[k] * Eigen::Map<const Matrix34>(skin.matrices + 12 * joints[k]);
    const Eigen::Matrix3f a = blend.leftCols<3>();
    Eigen::Matrix3f cofactor;
    cofactor << a.col(1).cross(a.col(2)), a.col(2).cross(a.col(0)), a.col(0).cross(a.col(1));
    Eigen::Map<Eigen::Vector3f>(skin.out_positions + 3 * v) =
        a * Eigen::Map<const Eigen::Vector3f>(skin.positions + 3 * v) + blend.col(3);
    Eigen::Map<Eigen::Vector3f>(skin.out_normals + 3 * v) =
        (cofactor * Eigen::Map<const Eigen::Vector3f>(skin.normals + 3 * v)).normalized();
  }
}

}  // namespace marionette::bench
