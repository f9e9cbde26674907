#include "marionette/ik/ik_solve_job.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// R(axis, angle) without the quaternion detour of AngleAxis: one sin and one cos.
Eigen::Matrix3d elementary_rotation(Axis axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  switch (axis) {
    case Axis::X: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case Axis::Y: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    case Axis::Z: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

// Forward kinematics over the active slots only, from `angles`; fills world transforms and the Euler axes
// the Jacobian needs. Slots are in joint order, so parents come first.
void chain_fk(const Skeleton& skeleton, const Pose& start, const Eigen::VectorXd& angles, IkWorkspace& w) {
  const bool scaled = !start.scales.empty();
  for (std::size_t s = 0; s < w.active.size(); ++s) {
    const IkWorkspace::Active& a = w.active[s];
    const int parent = skeleton.joint(a.joint).parent;
    const Transform& above = a.parent_slot >= 0 ? w.world[static_cast<std::size_t>(a.parent_slot)]
                             : parent >= 0      ? w.start_model[static_cast<std::size_t>(parent)]
                                                : Transform::Identity();
    Eigen::Matrix3d rotation;
    if (a.dof >= 0) {
      const EulerOrder& order = w.order[s];
      const Eigen::Matrix3d r0 = elementary_rotation(order.axes[0], angles(a.dof));
      const Eigen::Matrix3d r01 = r0 * elementary_rotation(order.axes[1], angles(a.dof + 1));
      rotation = r01 * elementary_rotation(order.axes[2], angles(a.dof + 2));
      // Channel k turns about its axis as carried by the channels before it, in the parent's frame.
      Eigen::Matrix3d local_axes;
      local_axes.col(0) = unit_axis(order.axes[0]);
      local_axes.col(1) = r0.col(static_cast<int>(order.axes[1]));
      local_axes.col(2) = r01.col(static_cast<int>(order.axes[2]));
      w.local_axes[s] = local_axes;
      if (scaled) {
        w.axes[s] = local_axes;
        w.parent_linear[s] = above.linear();
        w.parent_inverse[s] = above.linear().inverse();
      } else {
        w.axes[s].noalias() = above.linear() * local_axes;
      }
    } else {
      rotation = start.rotations[static_cast<std::size_t>(a.joint)].toRotationMatrix();
    }
    if (scaled) rotation *= start.scales[static_cast<std::size_t>(a.joint)].asDiagonal();
    const Eigen::Vector3d t = a.translation_dof >= 0 ? Eigen::Vector3d(angles.segment<3>(a.translation_dof))
                                                     : start.translations[static_cast<std::size_t>(a.joint)];
    Transform& world = w.world[s];
    world.linear().noalias() = above.linear() * rotation;
    world.translation().noalias() = above.linear() * t;
    world.translation() += above.translation();
  }
}

// e_i = w_i (target_i - p_i); returns |e|^2.
double fill_error(const IkWorkspace& w, Eigen::VectorXd& error) {
  for (std::size_t e = 0; e < w.effector_slot.size(); ++e) {
    const Eigen::Vector3d& p = w.world[static_cast<std::size_t>(w.effector_slot[e])].translation();
    error.segment<3>(static_cast<Eigen::Index>(3 * e)) = w.effector_weight[e] * (w.effector_target[e] - p);
  }
  return error.squaredNorm();
}

void fill_jacobian(const Pose& start, IkWorkspace& w) {
  const bool scaled = !start.scales.empty();
  w.jacobian.setZero();
  for (std::size_t e = 0; e < w.effector_slot.size(); ++e) {
    const auto row = static_cast<Eigen::Index>(3 * e);
    const int effector_slot = w.effector_slot[e];
    const Eigen::Vector3d& p = w.world[static_cast<std::size_t>(effector_slot)].translation();
    const double weight = w.effector_weight[e];
    for (int i = w.influence_begin[e]; i < w.influence_begin[e + 1]; ++i) {
      const auto s = static_cast<std::size_t>(w.influence[static_cast<std::size_t>(i)]);
      const IkWorkspace::Active& a = w.active[s];
      // A joint's own rotation does not move its origin.
      if (a.dof >= 0 && static_cast<int>(s) != effector_slot) {
        const Eigen::Vector3d d = p - w.world[s].translation();
        for (int k = 0; k < 3; ++k) {
          Eigen::Vector3d column;
          if (scaled) {
            // d/da (L R S x) = L (u x (L^-1 d)) in the parent's frame L.
            column = w.parent_linear[s] * w.axes[s].col(k).cross(w.parent_inverse[s] * d);
          } else {
            column = w.axes[s].col(k).cross(d);
          }
          w.jacobian.block<3, 1>(row, a.dof + k) = weight * column;
        }
      }
      // A root's translation is in the model frame (the identity above it).
      if (a.translation_dof >= 0) w.jacobian.block<3, 3>(row, a.translation_dof) = weight * Eigen::Matrix3d::Identity();
    }
  }
}

// J J^T = U S^2 U^T, into w.basis and w.singular2 (clamped at 0 against rounding).
template <class Solver>
bool decompose(Solver& solver, IkWorkspace& w) {
  solver.compute(w.gram);
  if (solver.info() != Eigen::Success) return false;
  w.basis = solver.eigenvectors();
  w.singular2 = solver.eigenvalues().cwiseMax(0.0);
  return true;
}

void project_onto_limits(const IkWorkspace& w, Eigen::VectorXd& angles) {
  angles = angles.cwiseMax(w.lower).cwiseMin(w.upper);
}

// Effectors, chains, DOF columns, start angles and limits, and buffers sized; returns the chains' reach.
double prepare(const IkSolveJob& job, IkWorkspace& w, IkResult& result) {
  const Skeleton& s = *job.skeleton;
  const ChannelLayout* layout = job.layout;
  const Pose* start = job.start;
  const IkOptions& options = job.options;
  const int chain_length = job.chain_length;
  const JointLimits* limits = job.limits;
  const int n = s.joint_count();
  const auto size = static_cast<std::size_t>(n);

  w.start_model.resize(size);
  LocalToModelJob{&s, start, Transform::Identity(), w.start_model}.run();

  // Effectors: the targets, then the pins not already among them, held where they start.
  w.effector_joint.clear();
  w.effector_target.clear();
  w.effector_weight.clear();
  for (const IkEffector& e : job.effectors) {
    w.effector_joint.push_back(e.joint);
    w.effector_target.push_back(e.target);
    w.effector_weight.push_back(e.weight);
  }
  for (int pin : job.pins) {
    if (std::find(w.effector_joint.begin(), w.effector_joint.end(), pin) != w.effector_joint.end()) continue;
    w.effector_joint.push_back(pin);
    w.effector_target.push_back(w.start_model[static_cast<std::size_t>(pin)].translation());
    w.effector_weight.push_back(options.pin_weight);
  }
  const std::size_t effector_count = w.effector_joint.size();

  // Chains: mark 1 = on a path whose transform changes, 2 = its rotation is a DOF too.
  w.mark.assign(size, 0);
  for (int effector : w.effector_joint) {
    w.mark[static_cast<std::size_t>(effector)] = std::max(w.mark[static_cast<std::size_t>(effector)], 1);
    int j = s.joint(effector).parent;
    for (int count = 0; j >= 0 && (chain_length <= 0 || count < chain_length); ++count, j = s.joint(j).parent)
      w.mark[static_cast<std::size_t>(j)] =
          std::max(w.mark[static_cast<std::size_t>(j)], ik_can_rotate(layout, j) ? 2 : 1);
    // A moving root carries everything below it down to the effector.
    if (options.solve_root_translation)
      for (; j >= 0; j = s.joint(j).parent)
        w.mark[static_cast<std::size_t>(j)] = std::max(w.mark[static_cast<std::size_t>(j)], 1);
  }
  // A prior turns every joint it covers, and what is above such a joint moves with it.
  if (job.prior != nullptr)
    for (int j = 0; j < n; ++j) {
      if (!job.prior->covers(j) || !ik_can_rotate(layout, j)) continue;
      w.mark[static_cast<std::size_t>(j)] = 2;
      for (int a = s.joint(j).parent; a >= 0; a = s.joint(a).parent)
        w.mark[static_cast<std::size_t>(a)] = std::max(w.mark[static_cast<std::size_t>(a)], 1);
    }
  w.active.clear();
  w.order.clear();
  w.slot_of_joint.assign(size, -1);
  int columns = 0;
  for (int j = 0; j < n; ++j) {
    if (w.mark[static_cast<std::size_t>(j)] == 0) continue;
    IkWorkspace::Active a;
    a.joint = j;
    const int parent = s.joint(j).parent;
    a.parent_slot = parent >= 0 ? w.slot_of_joint[static_cast<std::size_t>(parent)] : -1;
    if (w.mark[static_cast<std::size_t>(j)] == 2) {
      a.dof = columns;
      columns += 3;
      result.moved_joints.push_back(j);
    }
    if (parent < 0 && options.solve_root_translation) {
      a.translation_dof = columns;
      columns += 3;
    }
    w.slot_of_joint[static_cast<std::size_t>(j)] = static_cast<int>(w.active.size());
    w.active.push_back(a);
    w.order.push_back(editing_order(layout, j));
  }
  result.degrees_of_freedom = columns;

  w.effector_slot.clear();
  w.influence_begin.assign(1, 0);
  w.influence.clear();
  for (int effector : w.effector_joint) {
    const int slot = w.slot_of_joint[static_cast<std::size_t>(effector)];
    w.effector_slot.push_back(slot);
    for (int t = slot; t >= 0; t = w.active[static_cast<std::size_t>(t)].parent_slot) {
      const IkWorkspace::Active& a = w.active[static_cast<std::size_t>(t)];
      if (a.dof >= 0 || a.translation_dof >= 0) w.influence.push_back(t);
    }
    w.influence_begin.push_back(static_cast<int>(w.influence.size()));
  }

  // Reach: the longest chain's length, the scale of damping and of the translation step.
  double reach = 0.0;
  for (std::size_t e = 0; e < effector_count; ++e) {
    double length = 0.0;
    for (int t = w.effector_slot[e]; t >= 0; t = w.active[static_cast<std::size_t>(t)].parent_slot) {
      const int joint = w.active[static_cast<std::size_t>(t)].joint, parent = s.joint(joint).parent;
      if (parent >= 0)
        length += (w.start_model[static_cast<std::size_t>(joint)].translation() -
                   w.start_model[static_cast<std::size_t>(parent)].translation())
                      .norm();
    }
    reach = std::max(reach, length);
  }
  // An effector with no bones above it (a root dragged by its translation) takes the skeleton's extent.
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    Eigen::AlignedBox3d box;
    for (const Transform& t : w.start_model) box.extend(t.translation());
    reach = box.isEmpty() ? 0.0 : box.diagonal().norm();
    if (!(reach > 0.0) || !std::isfinite(reach)) reach = 1.0;
  }

  const auto dofs = static_cast<Eigen::Index>(columns);
  const auto rows = static_cast<Eigen::Index>(3 * effector_count);
  w.angles.resize(dofs);
  w.lower.setConstant(dofs, -kInfinity);
  w.upper.setConstant(dofs, kInfinity);
  w.limited.setConstant(dofs, false);
  for (const IkWorkspace::Active& a : w.active) {
    const auto j = static_cast<std::size_t>(a.joint);
    if (a.dof >= 0) {
      const Eigen::Vector3d start_angles =
          job.start_degrees.empty() ? quaternion_to_euler(start->rotations[j], editing_order(layout, a.joint))
                                    : Eigen::Vector3d(job.start_degrees[j] * kDegreesToRadians);
      w.angles.segment<3>(a.dof) = start_angles;
      if (limits != nullptr)
        for (int k = 0; k < 3; ++k) {
          const AxisLimit& limit = limits->joints[j][static_cast<std::size_t>(k)];
          if (!limit.enabled) continue;
          w.lower(a.dof + k) = limit.min_degrees * kDegreesToRadians;
          w.upper(a.dof + k) = limit.max_degrees * kDegreesToRadians;
          w.limited(a.dof + k) = true;
        }
    }
    if (a.translation_dof >= 0) w.angles.segment<3>(a.translation_dof) = start->translations[j];
  }
  // A start outside the limits is brought inside them: the limits hold for every solved pose.
  project_onto_limits(w, w.angles);

  w.world.resize(w.active.size());
  w.axes.resize(w.active.size());
  w.parent_linear.resize(w.active.size());
  w.parent_inverse.resize(w.active.size());
  w.local_axes.resize(w.active.size());
  w.error.resize(rows);
  w.trial_error.resize(rows);
  w.trial.resize(dofs);
  w.step.resize(dofs);
  w.jacobian.resize(rows, dofs);
  w.gram.resize(rows, rows);
  w.basis.resize(rows, rows);
  w.singular2.resize(rows);
  w.projected.resize(rows);
  w.scaled.resize(rows);
  w.solved.resize(rows);
  return reach;
}

// The divisor that clamps a step: no angle turns more than max_step, no root moves more than max_step x reach.
double step_shrink(const IkWorkspace& w, const Eigen::VectorXd& step, double max_step, double reach) {
  double shrink = 1.0;
  for (const IkWorkspace::Active& a : w.active) {
    if (a.dof >= 0) shrink = std::max(shrink, step.segment<3>(a.dof).cwiseAbs().maxCoeff() / max_step);
    if (a.translation_dof >= 0)
      shrink = std::max(shrink, step.segment<3>(a.translation_dof).norm() / (max_step * reach));
  }
  return shrink;
}

// `pose` with the DOFs' rotations and the roots' translations from `angles` (other joints as they are).
void write_angles(const IkWorkspace& w, const Eigen::VectorXd& angles, Pose& pose) {
  for (std::size_t slot = 0; slot < w.active.size(); ++slot) {
    const IkWorkspace::Active& a = w.active[slot];
    const auto j = static_cast<std::size_t>(a.joint);
    if (a.dof >= 0) pose.rotations[j] = euler_to_quaternion(angles.segment<3>(a.dof), w.order[slot]);
    if (a.translation_dof >= 0) pose.translations[j] = angles.segment<3>(a.translation_dof);
  }
}

// The first phase with a prior: Levenberg-Marquardt over [angles, latent] on
//   E = |e|^2 / scale^2 + weight P,   grad = -2/scale^2 J^T e + weight T^T grad P,
//   H ~ 2/scale^2 J^T J + weight T^T H_P T,
// T the map from the DOFs to the prior's variables: an Euler angle turns its joint about its axis in the
// parent's frame (a column of local_axes), a root translation moves joint 0. Leaves w.angles and w.latent at
// the best point found; returns the accepted steps.
int solve_prior_phase(const IkSolveJob& job, IkWorkspace& w, double reach) {
  const IkPosePrior& prior = *job.prior;
  const Skeleton& s = *job.skeleton;
  const IkOptions& options = job.options;
  const auto dofs = w.angles.size();
  const Eigen::Index latent_size = prior.latent_dimensions();
  const Eigen::Index size = dofs + latent_size;
  const Eigen::Index prior_size = 3 * s.joint_count() + 3 + latent_size;
  const double scale = options.constraint_scale * reach;
  const double inv_scale2 = 1.0 / (scale * scale);
  const double weight = job.prior_weight;

  w.prior_pose = *job.start;
  write_angles(w, w.angles, w.prior_pose);
  prior.start_latent(w.prior_pose, w.latent);
  if (w.latent.size() != latent_size) return 0;

  // The objective at (angles, latent): FK into w.world, e into `error`; the prior's gradient and Hessian
  // where asked for.
  const auto objective = [&](const Eigen::VectorXd& angles, const Eigen::VectorXd& latent, Eigen::VectorXd& error,
                             bool derivatives) {
    chain_fk(s, *job.start, angles, w);
    const double error2 = fill_error(w, error);
    write_angles(w, angles, w.prior_pose);
    const double energy = prior.evaluate(w.prior_pose, latent, derivatives ? &w.prior_gradient : nullptr,
                                         derivatives ? &w.prior_hessian : nullptr);
    return inv_scale2 * error2 + weight * energy;
  };
  double value = objective(w.angles, w.latent, w.error, true);
  if (!std::isfinite(value)) return 0;

  // Per DOF: the row of the prior's variables it moves and its direction there (3 rows: an axis).
  const auto prior_row = [&](const IkWorkspace::Active& a, bool translation) {
    return translation ? 3 * s.joint_count() : 3 * a.joint;
  };
  double damping = 1e-3;
  int accepted_steps = 0;
  for (int iteration = 0; iteration < options.prior_iterations; ++iteration) {
    if (w.prior_gradient.size() != prior_size || w.prior_hessian.rows() != prior_size ||
        w.prior_hessian.cols() != prior_size)
      break;
    fill_jacobian(*job.start, w);
    w.normal_matrix.setZero(size, size);
    w.normal_gradient.setZero(size);
    w.normal_matrix.topLeftCorner(dofs, dofs).noalias() = 2.0 * inv_scale2 * w.jacobian.transpose() * w.jacobian;
    w.normal_gradient.head(dofs).noalias() = -2.0 * inv_scale2 * w.jacobian.transpose() * w.error;
    // T^T H_P T and T^T grad P, block by block (3 DOFs of one joint at a time).
    for (std::size_t slot = 0; slot < w.active.size(); ++slot)
      for (int translation = 0; translation < 2; ++translation) {
        const IkWorkspace::Active& a = w.active[slot];
        const int column = translation ? a.translation_dof : a.dof;
        if (column < 0) continue;
        const Eigen::Matrix3d ta = translation ? Eigen::Matrix3d::Identity() : w.local_axes[slot];
        const Eigen::Index ra = prior_row(a, translation != 0);
        w.normal_gradient.segment<3>(column) += weight * ta.transpose() * w.prior_gradient.segment<3>(ra);
        for (std::size_t slot_b = 0; slot_b < w.active.size(); ++slot_b)
          for (int translation_b = 0; translation_b < 2; ++translation_b) {
            const IkWorkspace::Active& b = w.active[slot_b];
            const int column_b = translation_b ? b.translation_dof : b.dof;
            if (column_b < 0) continue;
            const Eigen::Matrix3d tb = translation_b ? Eigen::Matrix3d::Identity() : w.local_axes[slot_b];
            w.normal_matrix.block<3, 3>(column, column_b) +=
                weight * ta.transpose() * w.prior_hessian.block<3, 3>(ra, prior_row(b, translation_b != 0)) * tb;
          }
        if (latent_size > 0) {
          const Eigen::MatrixXd cross =
              weight * ta.transpose() * w.prior_hessian.block(ra, prior_size - latent_size, 3, latent_size);
          w.normal_matrix.block(column, dofs, 3, latent_size) += cross;
          w.normal_matrix.block(dofs, column, latent_size, 3) += cross.transpose();
        }
      }
    if (latent_size > 0) {
      w.normal_gradient.tail(latent_size) = weight * w.prior_gradient.tail(latent_size);
      w.normal_matrix.bottomRightCorner(latent_size, latent_size) =
          weight * w.prior_hessian.bottomRightCorner(latent_size, latent_size);
    }
    // An angle at a limit that the descent direction pushes further out stays where it is.
    for (Eigen::Index i = 0; i < dofs; ++i) {
      if (!w.limited(i)) continue;
      const double push = -w.normal_gradient(i);
      if ((w.angles(i) <= w.lower(i) && push < 0.0) || (w.angles(i) >= w.upper(i) && push > 0.0)) {
        w.normal_matrix.row(i).setZero();
        w.normal_matrix.col(i).setZero();
        w.normal_matrix(i, i) = 1.0;
        w.normal_gradient(i) = 0.0;
      }
    }
    const Eigen::VectorXd diagonal =
        w.normal_matrix.diagonal().cwiseMax(1e-9 * (1.0 + w.normal_matrix.diagonal().maxCoeff()));
    bool accepted = false;
    double improvement = 0.0;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      w.damped_matrix = w.normal_matrix;
      w.damped_matrix.diagonal() += damping * diagonal;
      w.normal_solver.compute(w.damped_matrix);
      if (w.normal_solver.info() != Eigen::Success) {
        damping *= 4.0;
        continue;
      }
      w.normal_step = w.normal_solver.solve(-w.normal_gradient);
      const double shrink = step_shrink(w, w.normal_step, options.max_step, reach);
      w.trial = w.angles + w.normal_step.head(dofs) / shrink;
      project_onto_limits(w, w.trial);
      w.trial_latent = w.latent + w.normal_step.tail(latent_size) / shrink;
      const double trial_value = objective(w.trial, w.trial_latent, w.trial_error, false);
      if (std::isfinite(trial_value) && trial_value < value) {
        accepted = true;
        improvement = value - trial_value;
        value = trial_value;
        w.angles.swap(w.trial);
        w.latent.swap(w.trial_latent);
        damping = std::max(damping * 0.3, 1e-9);
      } else {
        damping *= 4.0;
      }
    }
    if (!accepted) break;
    ++accepted_steps;
    // The derivatives at the accepted point (and the FK the next Jacobian needs).
    value = objective(w.angles, w.latent, w.error, true);
    if (improvement <= 1e-5 * (std::abs(value) + improvement)) break;
  }
  return accepted_steps;
}

}  // namespace

bool ik_can_rotate(const ChannelLayout* layout, int joint) {
  return layout == nullptr || layout->channel_count() == 0 || layout->euler_order(joint).has_value();
}

bool IkSolveJob::validate() const {
  if (skeleton == nullptr || start == nullptr || output == nullptr) return false;
  const int n = skeleton->joint_count();
  const auto size = static_cast<std::size_t>(n);
  if (layout != nullptr && layout->joint_count() != n) return false;
  if (start->rotations.size() != size || start->translations.size() != size ||
      (!start->scales.empty() && start->scales.size() != size))
    return false;
  for (std::size_t j = 0; j < size; ++j)
    if (!start->rotations[j].coeffs().allFinite() || !finite(start->translations[j]) ||
        (!start->scales.empty() && !finite(start->scales[j])))
      return false;
  for (const IkEffector& e : effectors)
    if (e.joint < 0 || e.joint >= n || !finite(e.target) || !std::isfinite(e.weight) || e.weight < 0.0) return false;
  for (int pin : pins)
    if (pin < 0 || pin >= n) return false;
  if (limits != nullptr) {
    if (limits->joints.size() != size) return false;
    for (const auto& joint : limits->joints)
      for (const AxisLimit& axis : joint)
        if (axis.enabled && (!std::isfinite(axis.min_degrees) || !std::isfinite(axis.max_degrees) ||
                             axis.min_degrees > axis.max_degrees))
          return false;
  }
  if (!start_degrees.empty()) {
    if (start_degrees.size() != size) return false;
    for (const Eigen::Vector3d& d : start_degrees)
      if (!finite(d)) return false;
  }
  if (!output_degrees.empty() && output_degrees.size() != size) return false;
  const IkOptions& o = options;
  if (prior != nullptr && !(std::isfinite(prior_weight) && prior_weight >= 0.0 && std::isfinite(o.constraint_scale) &&
                            o.constraint_scale > 0.0 && o.prior_iterations >= 0))
    return false;
  return o.max_iterations >= 0 && std::isfinite(o.tolerance) && o.tolerance >= 0.0 && std::isfinite(o.damping) &&
         o.damping > 0.0 && std::isfinite(o.max_step) && o.max_step > 0.0 && std::isfinite(o.pin_weight) &&
         o.pin_weight >= 0.0;
}

bool IkSolveJob::jacobian(Eigen::MatrixXd& jacobian, std::vector<IkDof>* dofs) const {
  if (!validate()) return false;
  const auto storage = std::make_unique<IkWorkspace>();
  IkWorkspace& w = *storage;
  IkResult result;
  prepare(*this, w, result);
  chain_fk(*skeleton, *start, w.angles, w);
  fill_jacobian(*start, w);
  jacobian = w.jacobian;
  if (dofs != nullptr) {
    dofs->clear();
    for (const IkWorkspace::Active& a : w.active) {
      if (a.dof >= 0)
        for (int k = 0; k < 3; ++k) dofs->push_back({a.joint, k});
      if (a.translation_dof >= 0)
        for (int k = 0; k < 3; ++k) dofs->push_back({a.joint, 3 + k});
    }
  }
  return true;
}

IkResult IkSolveJob::run() const {
  IkResult result;
  if (!validate()) return result;
  result.valid = true;
  // The workspace holds the eigensolver's inline storage (~20 KB): on the heap, not the stack.
  std::unique_ptr<IkWorkspace> local;
  if (workspace == nullptr) local = std::make_unique<IkWorkspace>();
  IkWorkspace& w = workspace != nullptr ? *workspace : *local;
  const Skeleton& s = *skeleton;
  const double reach = prepare(*this, w, result);
  const std::size_t effector_count = w.effector_joint.size();
  const auto dofs = w.angles.size();
  const auto rows = w.error.size();

  const auto residual = [&](std::size_t e) {
    return (w.effector_target[e] - w.world[static_cast<std::size_t>(w.effector_slot[e])].translation()).norm();
  };
  const auto within_tolerance = [&] {
    for (std::size_t e = 0; e < effector_count; ++e)
      if (!(residual(e) <= options.tolerance)) return false;
    return true;
  };

  if (prior != nullptr && dofs > 0) {
    result.prior_iterations = solve_prior_phase(*this, w, reach);
  }
  chain_fk(s, *start, w.angles, w);
  double error = fill_error(w, w.error);
  if (error_history != nullptr) error_history->push_back(std::sqrt(error));
  const double min_damping = 1e-6 * reach;
  double damping = options.damping * reach;
  bool world_is_current = true;  // w.world holds the FK of w.angles (not of a rejected trial)
  if (dofs > 0 && std::isfinite(error)) {
    while (result.iterations < options.max_iterations && !within_tolerance()) {
      ++result.iterations;
      fill_jacobian(*start, w);
      // An angle held at a limit that the descent direction J^T e pushes further out leaves the step.
      for (Eigen::Index i = 0; i < dofs; ++i) {
        if (!w.limited(i)) continue;
        const double push = w.jacobian.col(i).dot(w.error);
        if ((w.angles(i) <= w.lower(i) && push < 0.0) || (w.angles(i) >= w.upper(i) && push > 0.0))
          w.jacobian.col(i).setZero();
      }
      // J J^T = U S^2 U^T gives J's singular values and left vectors; dq = J^T U (S^2 + l^2)^-1 U^T e is the
      // damped pseudo-inverse step V S / (S^2 + l^2) U^T e.
      w.gram.noalias() = w.jacobian * w.jacobian.transpose();
      if (!(rows <= IkWorkspace::kInlineRows ? decompose(w.inline_eigen, w) : decompose(w.eigen, w))) break;
      w.projected.noalias() = w.basis.transpose() * w.error;
      bool accepted = false, stalled = false;
      // Each retry multiplies the damping by 4; 12 of them span any useful range.
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
        const double damping2 = damping * damping;
        for (Eigen::Index i = 0; i < rows; ++i) w.scaled(i) = w.projected(i) / (w.singular2(i) + damping2);
        w.solved.noalias() = w.basis * w.scaled;
        w.step.noalias() = w.jacobian.transpose() * w.solved;
        const double shrink = step_shrink(w, w.step, options.max_step, reach);
        w.trial = w.angles + w.step / shrink;
        project_onto_limits(w, w.trial);
        chain_fk(s, *start, w.trial, w);
        const double trial_error = fill_error(w, w.trial_error);
        if (trial_error < error) {
          accepted = true;
          w.angles.swap(w.trial);
          w.error.swap(w.trial_error);
          const double improvement = error - trial_error;
          error = trial_error;
          world_is_current = true;
          damping = std::max(damping * 0.25, min_damping);
          if (error_history != nullptr) error_history->push_back(std::sqrt(error));
          // As far as it goes: an unreachable target's error stops falling.
          stalled = improvement <= 1e-12 * (error + improvement);
        } else {
          world_is_current = false;
          damping *= 4.0;
        }
      }
      if (!accepted || stalled) break;
    }
  }
  if (!world_is_current) chain_fk(s, *start, w.angles, w);

  result.residuals.resize(effector_count);
  for (std::size_t e = 0; e < effector_count; ++e) result.residuals[e] = residual(e);
  result.converged = within_tolerance();

  if (output != start) *output = *start;
  write_angles(w, w.angles, *output);
  if (!output_degrees.empty())
    for (const IkWorkspace::Active& a : w.active)
      if (a.dof >= 0)
        output_degrees[static_cast<std::size_t>(a.joint)] = w.angles.segment<3>(a.dof) / kDegreesToRadians;
  if (prior != nullptr && w.latent.size() == prior->latent_dimensions())
    result.prior_energy = prior->evaluate(*output, w.latent, nullptr, nullptr);
  return result;
}

}  // namespace marionette
