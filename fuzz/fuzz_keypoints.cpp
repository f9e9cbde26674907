// The three keypoint readers (io/keypoints_file) on arbitrary bytes, each input through COCO's, OpenPose's,
// our landmarks file's and the one the content suggests. InputError is the expected way to fail;
// anything else (a crash, another exception, a sanitizer report) is a bug. What reads must stay within the
// limits, and a landmarks file must write back and read again to the same text.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "marionette/io/input_error.hpp"
#include "marionette/io/keypoints_file.hpp"

#include "fuzz_bug.hpp"

namespace {

// One input through one reader; `format` nullopt: the guess.
void read(std::string_view text, std::optional<marionette::KeypointsFormat> format) {
  using namespace marionette;
  KeypointsOptions options;
  options.format = format;
  LandmarkSequence sequence;
  try {
    sequence = parse_keypoints(text, "fuzz.json", options);
  } catch (const InputError&) {
    return;
  }
  if (sequence.frames.size() > kMaxKeypointFrames) fuzz_bug("too many frames");
  for (const auto& frame : sequence.frames) {
    if (!frame) continue;
    if (!(frame->score >= 0 && frame->score <= 1)) fuzz_bug("a score outside [0, 1]");
    for (const ImageLandmark& l : frame->image)
      if (!(l.visibility >= 0 && l.visibility <= 1)) fuzz_bug("a visibility outside [0, 1]");
  }
  if (sequence.model == "coco" || sequence.model == "openpose") return;
  // Ours: what was read writes, and reads back to the same text.
  const std::string written = format_landmarks(sequence);
  options.format = KeypointsFormat::mediapipe;
  try {
    if (format_landmarks(parse_keypoints(written, "written.json", options)) != written)
      fuzz_bug("a round trip changed the file");
  } catch (const InputError&) {
    fuzz_bug("what was written does not read");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using marionette::KeypointsFormat;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const auto format : {std::optional(KeypointsFormat::coco), std::optional(KeypointsFormat::openpose),
                            std::optional(KeypointsFormat::mediapipe), std::optional<KeypointsFormat>()})
    read(text, format);
  return 0;
}
