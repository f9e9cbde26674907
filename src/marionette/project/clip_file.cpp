#include "marionette/project/clip_file.hpp"

#include <iterator>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "marionette/animation/retarget.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/project/document.hpp"

namespace marionette {

int load_clip_onto(Character& character, const std::filesystem::path& path) {
  const std::string file = path.string();
  Character source = open_document(file).character;
  if (source.clips.empty()) throw InputError(fmt::format("{}: expected a file with clips, found none", file));
  std::vector<Clip> clips;
  int matched = 0;  // the same for every clip: it depends on the two skeletons only
  for (const Clip& clip : source.clips) {
    RetargetedClip moved = retarget_clip_by_name(source.skeleton, clip, character.skeleton);
    matched = moved.matched_joints;
    clips.push_back({std::move(moved.clip)});
  }
  if (matched == 0)
    throw InputError(
        fmt::format("{}: expected joints named as in {}, found no name in common", file, character.source));
  character.clips.insert(character.clips.end(), std::make_move_iterator(clips.begin()),
                         std::make_move_iterator(clips.end()));
  character.warnings.insert(character.warnings.end(), source.warnings.begin(), source.warnings.end());
  const int unmatched = character.skeleton.joint_count() - matched;
  if (unmatched > 0)
    character.warnings.push_back(fmt::format(
        "{}: warning: {} of the {} joints of {} have no joint of their name here; they keep their rest transform", file,
        unmatched, character.skeleton.joint_count(), character.source));
  return static_cast<int>(source.clips.size());
}

}  // namespace marionette
