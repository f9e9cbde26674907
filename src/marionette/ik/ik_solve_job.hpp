#pragma once
// Inverse kinematics: moves the Euler angles of the effectors' ancestors (and optionally the root's
// translation) so that each effector joint reaches its target in model space, by damped least squares.
//
//  - Effectors: the targets given plus every pinned joint, which is held where the start pose puts it.
//  - Degrees of freedom: the three Euler angles, in editing_order (channel_layout.hpp), of up to `chain_length`
//    ancestors of each effector; a BVH joint whose rotation channels are not three of an Euler order cannot
//    be written back and stays as it is.
//  - Jacobian: analytic, column = axis x (p_effector - p_joint), each Euler channel's axis taken in the frame
//    it turns in (after the channels before it).
//  - Step: the pseudo-inverse through the singular value decomposition of J (from J J^T = U S^2 U^T, a
//    3E x 3E problem however many DOFs), singular values damped, dq = V S/(S^2 + l^2) U^T e, then clamped.
//    A step is accepted only when it lowers the weighted error; otherwise the damping grows and the step is
//    retried (Levenberg-Marquardt), so unreachable targets settle without jitter and a straight arm stays
//    stable.
//  - Joint limits clamp each angle after the step; an angle held at a limit drops out of the next step.
//  - With a pose prior (style IK, after Grochow et al. 2004), a first phase minimises
//      |e|^2 / (constraint_scale x reach)^2 + prior_weight x (-log p(pose, latent))
//    jointly over the angles and the prior's latent point, by Levenberg-Marquardt on the normal equations over
//    the DOFs (the prior supplies its gradient and a Gauss-Newton Hessian); every joint the prior covers is a
//    DOF, so the whole body follows it. The second phase is the solve above from that pose, so that reachable
//    targets are still met to the tolerance, by the smallest change to the likely pose.
// Joints outside the chains keep their start rotation exactly.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "marionette/ik/ik_pose_prior.hpp"
#include "marionette/ik/joint_limits.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct IkEffector {
  int joint = -1;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // model space (file units, before normalisation)
  double weight = 1.0;
};

struct IkOptions {
  int max_iterations = 100;
  // Stop when every effector is this close to its target (model units). 0 runs to the iteration limit or
  // until the error stops falling.
  double tolerance = 1e-4;
  // Initial damping l as a fraction of the chains' reach (so it is unit-free); it adapts from there.
  double damping = 0.01;
  // The largest change of any angle in one step (radians); root translation is clamped to that times reach.
  double max_step = 0.35;
  bool solve_root_translation = false;
  double pin_weight = 1.0;
  // With a prior: an effector this far from its target (a fraction of the reach) costs as much as one unit of
  // the prior's negative log-likelihood in the first phase.
  double constraint_scale = 0.01;
  // Steps of the prior's phase. On held-out Bandai clips the pose error was the same from 5 to 30 steps, and
  // no better when the effectors' weight was then raised tenfold for more rounds (the second phase's smallest
  // change does as well, for a fraction of the time).
  int prior_iterations = 8;
};

// One column of the Jacobian: Euler angle `channel` (0-2, in editing order) of `joint`, or for 3-5 the x, y, z
// of a root's translation.
struct IkDof {
  int joint = 0;
  int channel = 0;
};

struct IkResult {
  bool valid = false;      // false: validate() failed and nothing was written
  bool converged = false;  // every residual within the tolerance
  int iterations = 0;      // Jacobian evaluations (retried steps are not counted)
  int degrees_of_freedom = 0;
  // Distance of each effector from its target after the solve: the effectors given, then the pins.
  std::vector<double> residuals;
  std::vector<int> moved_joints;  // the joints whose rotation the solve may change, in index order
  int prior_iterations = 0;       // accepted steps of the prior's phase
  double prior_energy = 0.0;      // -log p of the solved pose and latent point (0 without a prior)
};

// Buffers a solve needs, kept between solves so that a solve of the same shape allocates nothing.
struct IkWorkspace {
  struct Active {  // a joint on a chain, from its topmost DOF down to the effectors
    int joint = 0;
    int parent_slot = -1;      // index into `active`, or -1: the parent's transform is fixed
    int dof = -1;              // first angle column of this joint, or -1
    int translation_dof = -1;  // first root translation column, or -1
  };
  std::vector<Active> active;
  std::vector<int> mark;               // per joint while the chains are found
  std::vector<int> slot_of_joint;      // joint -> active slot or -1
  std::vector<Transform> start_model;  // start pose, every joint
  std::vector<Transform> world;        // per active slot
  // Per active slot: the three Euler axes as columns (in the world; in the parent's frame for a pose with
  // scale, which also keeps the parent's linear part and its inverse).
  std::vector<Eigen::Matrix3d> axes, parent_linear, parent_inverse;
  std::vector<Eigen::Matrix3d> local_axes;  // per active slot: the Euler axes in the parent's frame
  std::vector<int> effector_joint, effector_slot;
  std::vector<double> effector_weight;
  std::vector<Eigen::Vector3d> effector_target;
  std::vector<int> influence_begin, influence;  // per effector: the active slots above it that have DOFs
  std::vector<int> dof_slot;                    // per 3-column DOF group: its active slot
  std::vector<EulerOrder> order;                // per active slot
  Eigen::VectorXd angles, trial, step, lower, upper, error, trial_error, projected, scaled, solved;
  Eigen::Matrix<bool, Eigen::Dynamic, 1> limited;  // per DOF: has a limit
  Eigen::MatrixXd jacobian, gram, basis;           // basis: the left singular vectors U, columns
  Eigen::VectorXd singular2;                       // the squared singular values S^2
  // Up to 16 effectors the eigensolver's storage is inline, so an iteration allocates nothing; beyond, the
  // dynamic one allocates a little per iteration.
  static constexpr int kInlineRows = 48;
  using InlineMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kInlineRows, kInlineRows>;
  Eigen::SelfAdjointEigenSolver<InlineMatrix> inline_eigen;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  // The prior's phase: its pose, latent point, gradient and Hessian, and the normal equations over
  // [angles, latent].
  Pose prior_pose;
  Eigen::VectorXd latent, trial_latent, prior_gradient, normal_gradient, normal_step;
  Eigen::MatrixXd prior_hessian, normal_matrix, damped_matrix;
  Eigen::LLT<Eigen::MatrixXd> normal_solver;  // damped, so positive definite: Cholesky (a failure adds damping)
};

struct IkSolveJob {
  const Skeleton* skeleton = nullptr;
  // The skeleton's BVH channels, one entry per joint: each joint's editing order and whether it can turn (see
  // ik_can_rotate). Null for a skeleton without them (glTF, FBX, COLLADA): X Y Z, every joint turns.
  const ChannelLayout* layout = nullptr;
  const Pose* start = nullptr;
  std::span<const IkEffector> effectors;
  std::span<const int> pins;  // joints held at their start position (a pin that is also an effector is ignored)
  // Ancestors of each effector the solve may turn; 0 or less: all of them, up to the root.
  int chain_length = 0;
  const JointLimits* limits = nullptr;  // null, or one entry per joint
  // Start angles (degrees, editing order) per joint, to continue from edited angles exactly; empty: from
  // start's rotations.
  std::span<const Eigen::Vector3d> start_degrees;
  IkOptions options;
  // Optional: a pose prior, weighted against the effectors' error (see above).
  const IkPosePrior* prior = nullptr;
  double prior_weight = 1.0;
  IkWorkspace* workspace = nullptr;  // optional; a local one otherwise

  Pose* output = nullptr;  // required: start with the solved joints replaced (may be `start` itself)
  // Optional, one per joint: the solved angles in degrees (editing order), written for moved_joints only.
  std::span<Eigen::Vector3d> output_degrees;
  // Optional: the weighted error |e| = sqrt(sum w_i^2 |target_i - p_i|^2) before the first step and after
  // each accepted step (for tests; it never rises).
  std::vector<double>* error_history = nullptr;

  bool validate() const;
  IkResult run() const;
  // The analytic Jacobian at the start pose: rows x, y, z of each effector (given ones, then pins) times its
  // weight, one column per DOF, described by `dofs`. False when validate() fails.
  bool jacobian(Eigen::MatrixXd& jacobian, std::vector<IkDof>* dofs = nullptr) const;
};

// Whether inverse kinematics can turn the joint: any joint of a skeleton without BVH channels (no layout, or one
// with no channels at all), and a BVH joint whose rotation channels form an Euler order (so the result can be
// written back).
bool ik_can_rotate(const ChannelLayout* layout, int joint);

}  // namespace marionette
