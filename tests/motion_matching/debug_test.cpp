#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <gtest/gtest.h>
#include "bandai.hpp"
#include "marionette/motion_matching/matching_run.hpp"
#include "marionette/skeleton/local_to_model.hpp"
using namespace marionette;
TEST(Debug, Walk) {
  std::vector<std::string> files;
  for (const char* folder : {"bandai-locomotion", "bandai-styles", "bandai-standing"})
    for (const auto& entry : std::filesystem::directory_iterator(marionette::testing::shared_data(std::string("bvh/") + folder)))
      files.push_back(std::string(folder) + "/" + entry.path().filename().string());
  std::sort(files.begin(), files.end());
  const marionette::testing::BandaiClips clips = marionette::testing::load_bandai(files);
  const MotionDatabase db = build_motion_database(clips.clips, {.fps = 60.0, .mirror = true});
  // DB's own sliding during contacts
  double sum = 0; int n = 0;
  std::vector<Transform> model(db.joint_count());
  Pose p;
  std::vector<Eigen::Vector3d> prev(2);
  const int feet[2] = {db.map.joint(HumanoidRole::LeftFoot), db.map.joint(HumanoidRole::RightFoot)};
  for (const MotionRange& r : db.ranges) for (int f = r.begin; f < r.end; ++f) {
    database_pose(db, f, p);
    const Transform g(Eigen::Translation3d(db.root_positions[f].cast<double>()) * db.root_facings[f].cast<double>());
    for (int j : db.skeleton.roots()) { p.rotations[j] = Eigen::Quaterniond(g.linear()) * p.rotations[j]; p.translations[j] = g * p.translations[j]; }
    LocalToModelJob{&db.skeleton, &p, Transform::Identity(), model}.run();
    for (int s = 0; s < 2; ++s) {
      Eigen::Vector3d x = model[feet[s]].translation();
      if (f > r.begin && (db.contacts[f] >> s & 1) && (db.contacts[f-1] >> s & 1)) { Eigen::Vector3d d = x - prev[s]; sum += std::hypot(d.x(), d.z()) * 60; ++n; }
      prev[s] = x;
    }
  }
  std::printf("db sliding during contacts %.2f cm/s over %d\n", sum / n, n);
  const MatchingDatabase matching = prepare_matching_database(db, {});
  const std::vector<MatchingInput> inputs = tour_inputs(60.0, (int)db.styles.size());
  MatchingState state = start_matching(matching, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput out;
  MatchingOptions o;
  std::array<Eigen::Vector3d, 2> last = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, 2> was{};
  double window = 0; int count = 0;
  Pose previous;
  for (int f = 0; f < (int)inputs.size(); ++f) {
    MatchingUpdateJob{&matching, &o, inputs[f], 1.0/60, &state, &out}.run();
    if (f > 0) for (int j = 1; j < db.joint_count(); ++j) { double c = previous.rotations[j].angularDistance(out.pose.rotations[j]) * 57.3; if (c > 24) std::printf("POP f %d joint %s %.1f T %d frame %d %s off %.1f\n", f, db.skeleton.joint(j).name.c_str(), c, (int)state.last_search_transitioned, (int)state.frame, db.range_of((int)state.frame).name.c_str(), state.rotation_offsets[j].norm()*57.3); }
    previous = out.pose;
    if (state.since_search == 0.0 && f >= 590 && f < 700) std::printf("search f %d beat %.3f best %.3f T %d %s traj1s %.2f %.2f sim v %.1f\n", f, state.last_query.cost_to_beat, state.last_search.cost, (int)state.last_search_transitioned, db.range_of((int)state.frame).name.c_str(), state.last_query.features[23], state.last_query.features[24], state.simulation.velocity.norm());
    for (int s = 0; s < 2; ++s) {
      Eigen::Vector3d x = out.model[feet[s]].translation();
      if (state.feet[s].contact && was[s]) { double v = std::hypot(x.x()-last[s].x(), x.z()-last[s].z())*60; window += v; ++count;
        if (v > 20) std::printf("f %d side %d v %.1f locked %d anim-lock %.1f rel %.1f T %d frame %d %s root-sim %.1f stick %.1f %.1f\n", f, s, v, state.feet[s].locked, (out.unlocked_feet[s]-state.feet[s].lock_position).norm(), state.feet[s].release_offset.norm(), (int)state.last_search_transitioned, (int)state.frame, db.range_of((int)state.frame).name.c_str(), (state.root_position - state.simulation.position).norm(), inputs[f].stick.x(), inputs[f].stick.y()); }
      last[s] = x; was[s] = state.feet[s].contact;
    }
    if (f % 120 == 119) { std::printf("t %.0f: sliding %.1f over %d\n", f/60.0, count ? window / count : 0.0, count); window = 0; count = 0; }
  }
}
