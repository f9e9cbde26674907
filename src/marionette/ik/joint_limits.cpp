#include "marionette/ik/joint_limits.hpp"

namespace marionette {

bool JointLimits::any_enabled() const {
  for (const auto& joint : joints)
    for (const AxisLimit& axis : joint)
      if (axis.enabled) return true;
  return false;
}

}  // namespace marionette
