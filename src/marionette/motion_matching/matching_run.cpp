#include "marionette/motion_matching/matching_run.hpp"

#include <algorithm>
#include <cmath>

#include "marionette/math/transform.hpp"

namespace marionette {
namespace {

Gait gait_of(const MatchingInput& input) { return input.dash ? Gait::Dash : input.run ? Gait::Run : Gait::Walk; }

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(p * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

std::vector<MotionQuery> recorded_queries(const MatchingDatabase& database, std::span<const MatchingInput> inputs,
                                          double fps) {
  MatchingOptions every_frame;
  every_frame.search_interval = 0.0;
  MatchingState state = start_matching(database, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  std::vector<MotionQuery> queries;
  for (const MatchingInput& in : inputs) {
    MatchingUpdateJob{&database, &every_frame, in, 1.0 / fps, &state, &output}.run();
    queries.push_back(state.last_query);
  }
  return queries;
}

double database_rotation_change_p999(const MotionDatabase& db) {
  std::vector<double> changes;
  const int joints = db.joint_count();
  for (const MotionRange& r : db.ranges)
    for (int f = r.begin + 1; f < r.end; ++f)
      for (int j = 0; j < joints; ++j) {
        if (db.skeleton.joint(j).parent < 0) continue;
        const Eigen::Quaternionf a = db.rotations[static_cast<std::size_t>(f - 1) * joints + j];
        const Eigen::Quaternionf b = db.rotations[static_cast<std::size_t>(f) * joints + j];
        changes.push_back(a.cast<double>().angularDistance(b.cast<double>()));
      }
  return percentile(std::move(changes), 0.999);
}

MatchingRun run_matching(const MatchingDatabase& database, const MatchingOptions& options,
                         std::span<const MatchingInput> inputs, double fps) {
  const MotionDatabase& db = *database.database;
  const int n = static_cast<int>(inputs.size());
  MatchingRun run;
  MatchingReport& report = run.report;
  report.frames = n;
  MatchingState state = start_matching(database, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  std::vector<double> search_times;
  std::vector<Eigen::Vector3d> roots(n);
  std::array<std::vector<Eigen::Vector3d>, 2> shown, animated;
  std::vector<std::array<bool, 2>> contacts(n);
  std::vector<double> desired_speeds(n), strafe_facings(n);
  run.poses.reserve(n);
  for (int f = 0; f < n; ++f) {
    MatchingUpdateJob{&database, &options, inputs[f], 1.0 / fps, &state, &output}.run();
    if (state.since_search == 0.0) search_times.push_back(state.last_search_microseconds);
    run.poses.push_back(output.pose);
    roots[f] = state.root_position;
    desired_speeds[f] = state.desired_velocity.norm();
    strafe_facings[f] = state.strafe_facing;
    const std::array<int, 2> feet = {db.map.joint(HumanoidRole::LeftFoot), db.map.joint(HumanoidRole::RightFoot)};
    for (int side = 0; side < 2; ++side) {
      shown[side].push_back(output.model[feet[side]].translation());
      animated[side].push_back(output.unlocked_feet[side]);
      contacts[f][side] = state.feet[side].contact;
    }
  }
  report.searches = state.searches;
  report.transitions = state.transitions;
  report.search_median_microseconds = percentile(search_times, 0.5);
  report.search_p99_microseconds = percentile(search_times, 0.99);

  // Sliding: horizontal foot speed between consecutive frames that both have the contact.
  double locked_sum = 0.0, unlocked_sum = 0.0;
  int samples = 0;
  for (int f = 1; f < n; ++f)
    for (int side = 0; side < 2; ++side) {
      if (!contacts[f][side] || !contacts[f - 1][side]) continue;
      const auto speed = [&](const std::vector<Eigen::Vector3d>& p) {
        const Eigen::Vector3d d = p[f] - p[f - 1];
        return std::hypot(d.x(), d.z()) * fps * db.cm_per_unit;
      };
      locked_sum += speed(shown[side]);
      unlocked_sum += speed(animated[side]);
      ++samples;
    }
  if (samples > 0) {
    report.foot_sliding_cm_per_s = locked_sum / samples;
    report.foot_sliding_unlocked_cm_per_s = unlocked_sum / samples;
  }

  // The root's velocity at a frame, over a tenth of a second either side.
  const int half = std::max(1, static_cast<int>(std::lround(0.1 * fps)));
  const auto root_velocity = [&](int f) {
    const int a = std::max(0, f - half), b = std::min(n - 1, f + half);
    return b > a ? Eigen::Vector3d((roots[b] - roots[a]) * fps / (b - a)) : Eigen::Vector3d::Zero();
  };
  // Spans of constant input.
  std::vector<std::pair<int, int>> spans;
  for (int f = 0; f < n;) {
    int end = f + 1;
    while (end < n && inputs[end].stick == inputs[f].stick && inputs[end].run == inputs[f].run &&
           inputs[end].dash == inputs[f].dash && inputs[end].strafe == inputs[f].strafe &&
           inputs[end].style == inputs[f].style)
      ++end;
    spans.emplace_back(f, end);
    f = end;
  }
  const int second = static_cast<int>(std::lround(fps));
  const double walk_speed = database.speed(Gait::Walk, 0);
  for (std::size_t s = 0; s < spans.size(); ++s) {
    const auto [begin, end] = spans[s];
    const MatchingInput& in = inputs[begin];
    const double length = std::min(in.stick.norm(), 1.0);
    const bool direction_changed =
        s == 0 || inputs[spans[s - 1].first].stick.norm() < 0.1 ||
        inputs[spans[s - 1].first].stick.normalized().dot(in.stick.normalized()) < std::cos(10.0 * kDegreesToRadians);
    if (length >= 0.1 && direction_changed && end - begin > second) {
      const Eigen::Vector3d v = root_velocity(begin + second);
      const double moving = std::atan2(v.x(), v.z()), wanted = std::atan2(in.stick.x(), in.stick.y());
      report.heading_errors_degrees.push_back(std::abs(wrapped_angle(moving - wanted)) / kDegreesToRadians);
    }
    if (length >= 0.5 && end - begin >= 2 * second) {
      double sum = 0.0, desired = 0.0;
      for (int f = begin + second; f < end; ++f) {
        const Eigen::Vector3d v = root_velocity(f);
        sum += std::hypot(v.x(), v.z());
        desired += desired_speeds[f];
      }
      // Strafing, the gait is the one the stick asks for relative to the facing held.
      Gait gait = gait_of(in);
      if (in.strafe) {
        const double facing = strafe_facings[begin + second];
        const Eigen::Vector2d forward(std::sin(facing), std::cos(facing));
        const Eigen::Vector2d stick = in.stick.normalized();
        const double ahead = stick.dot(forward), side = stick.x() * forward.y() - stick.y() * forward.x();  // + left
        gait = ahead < -0.7 ? Gait::Back : side > 0.7 ? Gait::SideLeft : side < -0.7 ? Gait::SideRight : gait;
      }
      // The speed the controller asked for: the database's for the gait (and, strafing, the direction), times
      // the stick's length.
      report.speeds.push_back({gait, sum / (end - begin - second), desired / (end - begin - second)});
    }
    if (length < 0.01 && s > 0 && inputs[spans[s - 1].first].stick.norm() >= 0.1) {
      double stopped = -1.0;
      for (int f = begin; f < end; ++f) {
        const Eigen::Vector3d v = root_velocity(f);
        if (std::hypot(v.x(), v.z()) < 0.1 * walk_speed) {
          stopped = (f - begin) / fps;
          break;
        }
      }
      report.stop_seconds.push_back(stopped);
    }
  }
  report.heading_error_median_degrees = percentile(report.heading_errors_degrees, 0.5);

  // Pops.
  const double limit = database_rotation_change_p999(db) * db.fps / fps;
  report.database_p999_degrees = limit / kDegreesToRadians;
  const int joints = db.joint_count();
  for (int f = 1; f < n; ++f) {
    bool pop = false;
    for (int j = 0; j < joints; ++j) {
      if (db.skeleton.joint(j).parent < 0) continue;
      const double change = run.poses[f - 1].rotations[j].angularDistance(run.poses[f].rotations[j]);
      report.largest_joint_change_degrees = std::max(report.largest_joint_change_degrees, change / kDegreesToRadians);
      pop |= change > 2.0 * limit;
    }
    report.pops += pop;
  }
  return run;
}

std::vector<MatchingInput> tour_inputs(double fps, int style_count) {
  struct Leg {
    double seconds;
    Eigen::Vector2d stick;
    bool run = false, dash = false, strafe = false;
    int style = 0;
    double circle = 0.0;  // degrees a second the stick turns
  };
  const Eigen::Vector2d still(0.0, 0.0), ahead(0.0, 1.0), left(1.0, 0.0), right(-1.0, 0.0), back(0.0, -1.0);
  const int second_style = style_count > 1 ? 1 : 0, third_style = style_count > 2 ? 2 : 0;
  const std::vector<Leg> legs = {
      {1.0, still},
      {3.0, ahead},
      {3.0, left},
      {3.0, right},
      {1.5, still},
      {6.0, ahead, false, false, false, 0, 60.0},
      {3.0, ahead, true},
      {3.0, ahead, false, true},
      {1.5, still},
      {2.0, ahead, false, false, true},
      {2.0, left, false, false, true},
      {2.0, back, false, false, true},
      {2.0, right, false, false, true},
      {1.5, still},
      {3.0, ahead, false, false, false, second_style},
      {3.0, ahead, false, false, false, third_style},
      {1.5, still},
  };
  std::vector<MatchingInput> out;
  for (const Leg& leg : legs) {
    const int frames = static_cast<int>(std::lround(leg.seconds * fps));
    for (int f = 0; f < frames; ++f) {
      MatchingInput in;
      const double angle = leg.circle * kDegreesToRadians * f / fps;
      in.stick = Eigen::Rotation2Dd(-angle) * leg.stick;
      in.run = leg.run;
      in.dash = leg.dash;
      in.strafe = leg.strafe;
      in.style = leg.style;
      out.push_back(in);
    }
  }
  return out;
}

}  // namespace marionette
