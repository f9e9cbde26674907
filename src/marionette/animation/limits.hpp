#pragma once
// How long, how fast and how finely the library lets input make a clip: the BVH reader, projects, the
// timeline's keys and bake all check against these, so that no file or option makes later code allocate or
// loop without bound.
#include <limits>

namespace marionette {

// The most frames a channel clip may declare (BVH "Frames:"); its rows must be there too.
inline constexpr int kMaxFrames = std::numeric_limits<int>::max();
// The latest time a key or a clip's length may have, in seconds (a day): it bounds what sampling makes.
inline constexpr double kMaxKeyTime = 86400.0;
// The highest frame rate of keyed clips and of baking, in frames a second.
inline constexpr double kMaxFps = 10000.0;
// The most samples a clip is baked to (keys_to_channel_clip, keys_to_track_clip), so that a long clip at
// a high rate fails plainly rather than filling memory.
inline constexpr double kMaxBakedSamples = 2e5;  // half an hour at 100 fps
// And the most samples times joints, since each joint sample takes memory (up to about 200 bytes as cubic
// glTF tracks): 30 000 samples of 100 joints, 1 000 of 3 000.
inline constexpr double kMaxBakedJointSamples = 3e6;
// The most samples a project's keys are read as when it is loaded as a character (a few hundred MB for a
// hundred joints): a long clip is sampled more coarsely instead.
inline constexpr double kMaxLoadedProjectSamples = 2e4;

}  // namespace marionette
