#pragma once
// A whole run of a motion-matching character on scripted input (one input per output frame), and what it
// achieved: the quality figures of the headless mode (`marionette match run`) and of the tests.
#include <span>
#include <string>
#include <vector>

#include "marionette/motion_matching/matching_character.hpp"

namespace marionette {

struct MatchingReport {
  int frames = 0, searches = 0, transitions = 0;
  double search_median_microseconds = 0.0, search_p99_microseconds = 0.0;
  // Mean horizontal speed of each foot while the playing frame has it in contact (cm/s), as shown (with
  // locking) and as animated (before locking).
  double foot_sliding_cm_per_s = 0.0, foot_sliding_unlocked_cm_per_s = 0.0;
  // Per change of the stick's direction held for at least 1 s: the angle between the stick and the root's
  // direction of motion 1 s after the change (degrees); their median.
  std::vector<double> heading_errors_degrees;
  double heading_error_median_degrees = 0.0;
  // Per input held for at least 2 s: the root's mean speed over the hold after its first second, and the
  // speed the controller asked for (the database's for the gait, times the stick's length).
  struct GaitSpeed {
    Gait gait = Gait::Walk;
    double reached = 0.0, expected = 0.0;  // units per second
  };
  std::vector<GaitSpeed> speeds;
  // Per release of the stick: seconds until the root moves slower than a tenth of the walk speed (-1: never).
  std::vector<double> stop_seconds;
  // The largest change of any non-root joint's local rotation between two output frames (degrees), against
  // the database's own 99.9th percentile at the output's rate; frames above twice that are pops.
  double largest_joint_change_degrees = 0.0, database_p999_degrees = 0.0;
  int pops = 0;
};

struct MatchingRun {
  std::vector<Pose> poses;  // one per input, local, roots in the world
  MatchingReport report;
};

// Runs `inputs` at `fps` from a character standing at the origin facing +Z. Deterministic: the same inputs
// give the same poses, bit for bit (timings only go into the report).
MatchingRun run_matching(const MatchingDatabase& database, const MatchingOptions& options,
                         std::span<const MatchingInput> inputs, double fps);

// The database's 99.9th percentile of non-root joints' local rotation change between consecutive frames
// (radians per frame at the database's rate).
double database_rotation_change_p999(const MotionDatabase& db);

// The queries the controller makes on `inputs` at `fps` when it searches at every frame: benchmarks time them.
std::vector<MotionQuery> recorded_queries(const MatchingDatabase& database, std::span<const MatchingInput> inputs,
                                          double fps);

// The p-quantile of `samples` by nearest rank (0.5: the median); 0 for none.
double percentile(std::vector<double> samples, double p);

// A 42 s tour of what a player does, one input per frame at `fps`: stand, walk ahead, turn 90 then 180
// degrees, stop, walk a circle, run, dash, stop, strafe a square (facing held), and walk in the database's
// second and third styles (where it has them), then stop. Tests, benchmarks and `bench match` run it.
std::vector<MatchingInput> tour_inputs(double fps, int style_count);

}  // namespace marionette
