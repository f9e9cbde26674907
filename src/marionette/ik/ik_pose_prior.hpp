#pragma once
// A prior over poses that inverse kinematics adds to the effectors' error: the negative log-likelihood of the
// pose under a model learned from motion capture (pose_prior/), with variables of its own (a latent point)
// that the solver optimises jointly with the pose. The solver knows nothing else of the model.
#include <Eigen/Core>

#include "marionette/skeleton/pose.hpp"

namespace marionette {

class IkPosePrior {
 public:
  virtual ~IkPosePrior() = default;

  // Whether the prior scores this joint's rotation: the solver turns every such joint, on an effector's chain
  // or not, so that the whole body can follow the prior.
  virtual bool covers(int joint) const = 0;
  virtual int latent_dimensions() const = 0;
  // The latent point a solve from `pose` starts at (for a GPLVM, the most likely one given the pose).
  virtual void start_latent(const Pose& pose, Eigen::VectorXd& latent) const = 0;

  // -log p(pose, latent) up to a constant. Where `gradient` is not null, also its gradient and, in `hessian`,
  // a positive semi-definite (Gauss-Newton) approximation of its Hessian, over the variables
  //   [w_0 .. w_{n-1}, t, latent]
  // with w_j the rotation vector of a change exp([w_j]) R_j of joint j's local rotation (in its parent's frame)
  // and t the translation of joint 0 (the root): 3n + 3 + latent_dimensions() in all.
  virtual double evaluate(const Pose& pose, const Eigen::VectorXd& latent, Eigen::VectorXd* gradient,
                          Eigen::MatrixXd* hessian) const = 0;
};

}  // namespace marionette
