#include "marionette/project/clip_file.hpp"

#include <iterator>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "marionette/animation/bake.hpp"
#include "marionette/animation/retarget.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/project/document.hpp"
#include "marionette/retarget/retarget_clip.hpp"

namespace marionette {
namespace {

int namesakes(const Skeleton& from, const Skeleton& to) {
  int found = 0;
  for (const Joint& joint : to.joints()) found += from.find(joint.name).has_value();
  return found;
}

// One rig: every joint of the smaller skeleton has a namesake in the other (an export with extra nodes).
bool same_rig(const Skeleton& a, const Skeleton& b) {
  return a.joint_count() <= b.joint_count() ? namesakes(b, a) == a.joint_count() : namesakes(a, b) == b.joint_count();
}

// Each clip of `source` through the two skeletons' humanoid maps, sampled at its own frame rate (30 fps for
// keyframed clips), the feet planted during the source's contacts. Throws InputError naming the core roles a
// map misses.
std::vector<Clip> retarget_through_maps(const Character& source, const Character& target, const std::string& file) {
  const MappedHumanoid to = map_humanoid(target.skeleton, target.clips.empty() ? nullptr : &target.clips.front(),
                                         std::nullopt, "", target.source);
  std::vector<Clip> clips;
  for (const Clip& clip : source.clips) {
    // The reference per clip: where the rest pose is no body pose (Bandai), it is the clip's first frame.
    const MappedHumanoid from = map_humanoid(source.skeleton, &clip, std::nullopt, "", file);
    const RetargetRig rig = build_retarget_rig({&source.skeleton, &from.map, &from.reference.pose, source.layout()},
                                               {&target.skeleton, &to.map, &to.reference.pose, target.layout()});
    const double fps = clip.channels() ? 1.0 / clip.channels()->frame_time : RetargetClipOptions{}.fps;
    try {
      const RetargetedFrames frames = retarget_clip(rig, clip, {.fps = fps, .plant_feet = true});
      clips.push_back({keys_to_track_clip(target.skeleton, frames.keys, fps, TrackInterpolation::Linear)});
    } catch (const std::invalid_argument& e) {  // too many frames to bake
      throw InputError(fmt::format("{}: clip \"{}\": {}", file, clip.name(), e.what()));
    }
  }
  return clips;
}

}  // namespace

int load_clip_onto(Character& character, const std::filesystem::path& path) {
  const std::string file = path.string();
  Character source = open_document(file).character;
  if (source.clips.empty()) throw InputError(fmt::format("{}: expected a file with clips, found none", file));
  const int matched = namesakes(source.skeleton, character.skeleton);
  std::vector<Clip> clips;
  std::vector<std::string> notes;
  if (!same_rig(source.skeleton, character.skeleton)) {
    try {
      clips = retarget_through_maps(source, character, file);
      notes.push_back(
          fmt::format("{}: retargeted onto {} through the humanoid maps ({} of its {} joints have a namesake)", file,
                      character.source, matched, character.skeleton.joint_count()));
    } catch (const InputError&) {
      if (matched == 0) throw;  // neither one rig nor two humanoids: the error names the roles missing
    }
  }
  if (clips.empty()) {
    for (const Clip& clip : source.clips)
      clips.push_back({std::move(retarget_clip_by_name(source.skeleton, clip, character.skeleton).clip)});
    const int unmatched = character.skeleton.joint_count() - matched;
    if (unmatched > 0)
      notes.push_back(fmt::format(
          "{}: warning: {} of the {} joints of {} have no joint of their name here; they keep their rest transform",
          file, unmatched, character.skeleton.joint_count(), character.source));
  }
  character.clips.insert(character.clips.end(), std::make_move_iterator(clips.begin()),
                         std::make_move_iterator(clips.end()));
  character.warnings.insert(character.warnings.end(), source.warnings.begin(), source.warnings.end());
  character.warnings.insert(character.warnings.end(), notes.begin(), notes.end());
  return static_cast<int>(source.clips.size());
}

}  // namespace marionette
