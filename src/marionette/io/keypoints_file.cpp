#include "marionette/io/keypoints_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"

namespace marionette {
namespace {

using Kind = JsonCursor::Kind;

constexpr std::size_t kMaxModelBytes = 64;
constexpr std::size_t kMaxOpenPoseFrameBytes = std::size_t{64} << 20;

float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

// A flat array of exactly `count` numbers; a wrong length fails at the array, a wrong element at itself.
void read_numbers(JsonCursor& in, float* out, std::size_t count, std::string_view expected) {
  const std::size_t at = in.offset();
  in.enter_array(expected);
  std::size_t i = 0;
  while (in.next_element()) {
    if (i == count) in.fail_at(at, expected, in.describe_at(at));
    out[i++] = in.number_float("a number");
  }
  if (i != count) in.fail_at(at, expected, in.describe_at(at));
}

// An array of `N` rows of `M` numbers; `check(column, value)` says what a number should have been where it
// is out of range (nullptr where it is fine).
template <std::size_t N, std::size_t M, class Check>
void read_rows(JsonCursor& in, std::array<std::array<float, M>, N>& out, std::string_view expected,
               std::string_view expected_row, Check check) {
  const std::size_t at = in.offset();
  in.enter_array(expected);
  std::size_t row = 0;
  while (in.next_element()) {
    if (row == N) in.fail_at(at, expected, in.describe_at(at));
    const std::size_t row_at = in.offset();
    in.enter_array(expected_row);
    std::size_t column = 0;
    while (in.next_element()) {
      if (column == M) in.fail_at(row_at, expected_row, in.describe_at(row_at));
      const std::size_t value_at = in.offset();
      const float value = in.number_float("a number");
      if (const char* wanted = check(column, value)) in.fail_at(value_at, wanted, in.describe_at(value_at));
      out[row][column++] = value;
    }
    if (column != M) in.fail_at(row_at, expected_row, in.describe_at(row_at));
    ++row;
  }
  if (row != N) in.fail_at(at, expected, in.describe_at(at));
}
constexpr auto kAnyNumber = [](std::size_t, float) -> const char* { return nullptr; };

// An integer in [min, max].
std::int64_t read_integer(JsonCursor& in, std::int64_t min, std::int64_t max, std::string_view expected) {
  const std::size_t at = in.offset();
  const double v = in.number(expected);
  if (!(v >= static_cast<double>(min) && v <= static_cast<double>(max) && v == std::floor(v)))
    in.fail_at(at, expected, in.describe_at(at));
  return static_cast<std::int64_t>(v);
}

// A number in [min, max] (min excluded where `above_min`).
double read_in_range(JsonCursor& in, double min, double max, bool above_min, std::string_view expected) {
  const std::size_t at = in.offset();
  const double v = in.number(expected);
  if (v < min || v > max || (above_min && v == min)) in.fail_at(at, expected, in.describe_at(at));
  return v;
}

[[noreturn]] void fail_missing(const JsonCursor& in, std::size_t object_at, std::string_view field) {
  in.fail_at(object_at, fmt::format("a field \"{}\"", field), "an object without it");
}

// A person of COCO's 17 keypoints, in COCO's order.
struct CocoPerson {
  std::array<std::array<float, 3>, 17> keypoints{};  // x, y, score
  float score = 0;
};

// The best person of each image (or frame) id, and where the ids span; frame k of the result is id first + k.
class CocoImages {
 public:
  // `person` nullopt: the id is known to have nobody (an MMPose frame without instances).
  void add(const JsonCursor& in, std::size_t at, std::int64_t id, const std::optional<CocoPerson>& person) {
    Image& image = images_[id];
    if (person) {
      if (++image.people > kMaxKeypointPeople)
        in.fail_at(at, fmt::format("at most {} people in image {}", kMaxKeypointPeople, id), "more");
      if (!image.best || person->score > image.best->score) image.best = person;
    }
    const std::int64_t first = images_.begin()->first, last = images_.rbegin()->first;
    if (static_cast<std::uint64_t>(last - first) >= kMaxKeypointFrames)
      in.fail_at(at, fmt::format("image ids that span at most {} frames", kMaxKeypointFrames),
                 fmt::format("ids {} to {}", first, last));
  }

  LandmarkSequence sequence(const KeypointsOptions& options) const {
    LandmarkSequence out{options.width, options.height, options.fps, "coco", {}};
    if (images_.empty()) return out;
    const std::int64_t first = images_.begin()->first;
    out.frames.resize(static_cast<std::size_t>(images_.rbegin()->first - first + 1));
    for (const auto& [id, image] : images_) {
      if (!image.best) continue;
      const auto k = static_cast<std::size_t>(id - first);
      LandmarkFrame frame;
      frame.time = static_cast<double>(k) / options.fps;
      frame.score = clamp01(image.best->score);
      for (std::size_t j = 0; j < kCocoKeypointLandmarks.size(); ++j) {
        const auto& [x, y, score] = image.best->keypoints[j];
        frame.image[static_cast<std::size_t>(kCocoKeypointLandmarks[j])] = {x, y, 0.0f, clamp01(score)};
      }
      out.frames[k] = frame;
    }
    return out;
  }

 private:
  struct Image {
    std::optional<CocoPerson> best;
    std::size_t people = 0;
  };
  std::map<std::int64_t, Image> images_;
};

constexpr std::string_view kCocoResult =
    "a COCO result {\"image_id\": N, \"category_id\": 1, \"keypoints\": [x, y, score] x 17, \"score\": S}";
constexpr std::string_view kImageId = "an image id (an integer from 0)";

// [{"image_id", "category_id", "keypoints", "score"}, ...]; entries of other categories than person (1) are
// passed over.
LandmarkSequence read_coco_results(JsonCursor& in, const KeypointsOptions& options) {
  CocoImages images;
  in.enter_array("a COCO results list [{\"image_id\": N, \"keypoints\": [...], \"score\": S}, ...]");
  std::string key;
  while (in.next_element()) {
    const std::size_t at = in.offset();
    in.enter_object(kCocoResult);
    std::optional<std::int64_t> id;
    bool has_keypoints = false, has_score = false, person = true;
    CocoPerson p;
    while (in.next_key(key)) {
      if (key == "image_id") {
        id = read_integer(in, 0, std::int64_t{1} << 53, kImageId);
      } else if (key == "category_id") {
        person = read_integer(in, 0, std::int64_t{1} << 53, "a category id (an integer from 0)") == 1;
      } else if (key == "keypoints") {
        read_numbers(in, p.keypoints[0].data(), 51, "an array of 51 numbers (17 keypoints x [x, y, score])");
        has_keypoints = true;
      } else if (key == "score") {
        p.score = static_cast<float>(in.number_float("a score"));
        has_score = true;
      } else {
        in.skip();
      }
    }
    if (!id) fail_missing(in, at, "image_id");
    if (!has_keypoints) fail_missing(in, at, "keypoints");
    if (!has_score) fail_missing(in, at, "score");
    if (person) images.add(in, at, *id, p);
  }
  return images.sequence(options);
}

constexpr std::string_view kMmposeInstance =
    "an MMPose instance {\"keypoints\": [[x, y] x 17], \"keypoint_scores\": [17 numbers], ...}";

// What one entry of MMPose's instance_info holds: a frame ({"frame_id", "instances"}) or, for one image, an
// instance itself.
struct MmposeEntry {
  std::optional<std::int64_t> frame_id;
  bool has_instances = false;
  std::optional<CocoPerson> best;  // of the frame's instances, or the instance itself
  bool has_keypoints = false, has_scores = false;
  std::optional<float> bbox_score;
  CocoPerson instance;
};

// The instance fields of `key`, into entry.instance; false for a key that is none of them.
bool read_instance_field(JsonCursor& in, const std::string& key, MmposeEntry& entry) {
  if (key == "keypoints") {
    std::array<std::array<float, 2>, 17> points;
    read_rows(in, points, "an array of 17 keypoints [x, y]", "a keypoint [x, y]", kAnyNumber);
    for (std::size_t j = 0; j < 17; ++j)
      entry.instance.keypoints[j][0] = points[j][0], entry.instance.keypoints[j][1] = points[j][1];
    entry.has_keypoints = true;
  } else if (key == "keypoint_scores") {
    std::array<float, 17> scores;
    read_numbers(in, scores.data(), scores.size(), "an array of 17 keypoint scores");
    for (std::size_t j = 0; j < 17; ++j) entry.instance.keypoints[j][2] = scores[j];
    entry.has_scores = true;
  } else if (key == "bbox_score") {
    entry.bbox_score = in.number_float("a score");
  } else {
    return false;
  }
  return true;
}

// An instance's score: its box's, else its keypoints' mean.
CocoPerson finish_instance(const JsonCursor& in, std::size_t at, const MmposeEntry& entry) {
  if (!entry.has_keypoints) fail_missing(in, at, "keypoints");
  if (!entry.has_scores) fail_missing(in, at, "keypoint_scores");
  CocoPerson p = entry.instance;
  if (entry.bbox_score) {
    p.score = *entry.bbox_score;
  } else {
    float sum = 0;
    for (const auto& k : p.keypoints) sum += k[2];
    p.score = sum / 17.0f;
  }
  return p;
}

CocoPerson read_mmpose_instance(JsonCursor& in) {
  const std::size_t at = in.offset();
  in.enter_object(kMmposeInstance);
  MmposeEntry entry;
  std::string key;
  while (in.next_key(key))
    if (!read_instance_field(in, key, entry)) in.skip();
  return finish_instance(in, at, entry);
}

// {"meta_info": ..., "instance_info": [...]}: MMPose's demos (--save-predictions).
LandmarkSequence read_mmpose(JsonCursor& in, const KeypointsOptions& options) {
  const std::size_t root_at = in.offset();
  in.enter_object("MMPose predictions {\"instance_info\": [...]}");
  CocoImages images;
  bool has_info = false;
  std::string key;
  while (in.next_key(key)) {
    if (key != "instance_info") {
      in.skip();
      continue;
    }
    has_info = true;
    in.enter_array("a list of frames {\"frame_id\": N, \"instances\": [...]} or of instances");
    std::optional<bool> frames;  // what the first entry was: the rest must be alike
    while (in.next_element()) {
      const std::size_t at = in.offset();
      in.enter_object("a frame {\"frame_id\": N, \"instances\": [...]} or an MMPose instance");
      MmposeEntry entry;
      while (in.next_key(key)) {
        if (key == "frame_id") {
          entry.frame_id = read_integer(in, 0, std::int64_t{1} << 53, "a frame id (an integer from 0)");
        } else if (key == "instances") {
          entry.has_instances = true;
          const std::size_t list_at = in.offset();
          in.enter_array("an array of MMPose instances");
          std::size_t people = 0;
          while (in.next_element()) {
            if (++people > kMaxKeypointPeople)
              in.fail_at(list_at, fmt::format("at most {} instances", kMaxKeypointPeople), "more");
            const CocoPerson p = read_mmpose_instance(in);
            if (!entry.best || p.score > entry.best->score) entry.best = p;
          }
        } else if (!read_instance_field(in, key, entry)) {
          in.skip();
        }
      }
      const bool is_frame = entry.has_instances || entry.frame_id.has_value();
      if (frames && *frames != is_frame)
        in.fail_at(at,
                   *frames ? "a frame {\"frame_id\": N, \"instances\": [...]}, as the first entry is"
                           : "an instance, as the first entry is",
                   is_frame ? "a frame" : "an instance");
      frames = is_frame;
      if (is_frame) {
        if (!entry.frame_id) fail_missing(in, at, "frame_id");
        if (!entry.has_instances) fail_missing(in, at, "instances");
        images.add(in, at, *entry.frame_id, entry.best);
      } else {
        images.add(in, at, 0, finish_instance(in, at, entry));  // one image: its instances
      }
    }
  }
  if (!has_info) fail_missing(in, root_at, "instance_info");
  return images.sequence(options);
}

constexpr std::string_view kBody25 = "an array of 75 numbers (BODY_25: 25 keypoints x [x, y, c])";

// {"version": V, "people": [{"pose_keypoints_2d": [...], ...}, ...]}; nullopt for a frame with nobody.
std::optional<LandmarkFrame> read_openpose_frame(JsonCursor& in, double time) {
  const std::size_t root_at = in.offset();
  in.enter_object("an OpenPose frame {\"version\": V, \"people\": [...]}");
  bool has_people = false;
  std::array<std::array<float, 3>, 25> best{};
  float best_sum = 0;
  std::string key;
  while (in.next_key(key)) {
    if (key != "people") {
      in.skip();
      continue;
    }
    has_people = true;
    const std::size_t list_at = in.offset();
    in.enter_array("an array of people");
    std::size_t people = 0;
    while (in.next_element()) {
      if (++people > kMaxKeypointPeople)
        in.fail_at(list_at, fmt::format("at most {} people", kMaxKeypointPeople), "more");
      const std::size_t at = in.offset();
      in.enter_object("a person {\"pose_keypoints_2d\": [...], ...}");
      std::array<std::array<float, 3>, 25> keypoints{};
      bool has_keypoints = false;
      while (in.next_key(key)) {
        if (key == "pose_keypoints_2d") {
          read_numbers(in, keypoints[0].data(), 75, kBody25);
          has_keypoints = true;
        } else {
          in.skip();
        }
      }
      if (!has_keypoints) fail_missing(in, at, "pose_keypoints_2d");
      float sum = 0;
      for (const auto& k : keypoints) sum += clamp01(k[2]);
      if (sum > best_sum) best_sum = sum, best = keypoints;
    }
  }
  if (!has_people) fail_missing(in, root_at, "people");
  if (best_sum <= 0) return std::nullopt;
  LandmarkFrame frame;
  frame.time = time;
  frame.score = best_sum / 25.0f;
  for (std::size_t j = 0; j < kBody25KeypointLandmarks.size(); ++j)
    if (const auto landmark = kBody25KeypointLandmarks[j])
      frame.image[static_cast<std::size_t>(*landmark)] = {best[j][0], best[j][1], 0.0f, clamp01(best[j][2])};
  return frame;
}

const char* check_image_landmark(std::size_t column, float value) {
  return column == 3 && !(value >= 0 && value <= 1) ? "a visibility from 0 to 1" : nullptr;
}

LandmarkFrame read_landmark_frame(JsonCursor& in, double previous_time) {
  const std::size_t at = in.offset();
  in.enter_object("a frame {\"t\": seconds, \"score\": p, \"image\": [...], \"world\": [...]} or null");
  LandmarkFrame frame;
  bool has_time = false, has_score = false, has_image = false;
  std::string key;
  while (in.next_key(key)) {
    if (key == "t") {
      frame.time = read_in_range(in, previous_time, std::numeric_limits<double>::max(), false,
                                 fmt::format("a time in seconds from {}", previous_time));
      has_time = true;
    } else if (key == "score") {
      const std::size_t score_at = in.offset();
      frame.score = in.number_float("a score from 0 to 1");
      if (!(frame.score >= 0 && frame.score <= 1))
        in.fail_at(score_at, "a score from 0 to 1", in.describe_at(score_at));
      has_score = true;
    } else if (key == "image") {
      std::array<std::array<float, 4>, kBodyLandmarkCount> rows;
      read_rows(in, rows, "an array of 33 landmarks [x, y, z, visibility]", "a landmark [x, y, z, visibility]",
                check_image_landmark);
      for (std::size_t j = 0; j < rows.size(); ++j) frame.image[j] = {rows[j][0], rows[j][1], rows[j][2], rows[j][3]};
      has_image = true;
    } else if (key == "world") {
      std::array<std::array<float, 3>, kBodyLandmarkCount> rows;
      read_rows(in, rows, "an array of 33 points [x, y, z] in metres", "a point [x, y, z]", kAnyNumber);
      auto& world = frame.world.emplace();
      for (std::size_t j = 0; j < rows.size(); ++j) world[j] = {rows[j][0], rows[j][1], rows[j][2]};
    } else {
      in.skip();
    }
  }
  if (!has_time) fail_missing(in, at, "t");
  if (!has_score) fail_missing(in, at, "score");
  if (!has_image) fail_missing(in, at, "image");
  return frame;
}

LandmarkSequence read_landmarks(JsonCursor& in) {
  const std::size_t root_at = in.offset();
  in.enter_object("a landmarks file {\"width\": W, \"height\": H, \"fps\": F, \"model\": M, \"frames\": [...]}");
  LandmarkSequence out;
  bool has_width = false, has_height = false, has_fps = false, has_model = false, has_frames = false;
  const std::string side = fmt::format("a size in pixels from 0 to {}", kMaxKeypointImageSide);
  std::string key;
  while (in.next_key(key)) {
    if (key == "width") {
      out.width = static_cast<int>(read_integer(in, 0, kMaxKeypointImageSide, side));
      has_width = true;
    } else if (key == "height") {
      out.height = static_cast<int>(read_integer(in, 0, kMaxKeypointImageSide, side));
      has_height = true;
    } else if (key == "fps") {
      out.fps = read_in_range(in, 0, kMaxKeypointFps, true,
                              fmt::format("a frame rate above 0 and at most {}", kMaxKeypointFps));
      has_fps = true;
    } else if (key == "model") {
      const std::size_t at = in.offset();
      const std::string expected = fmt::format("a model name of 1 to {} bytes", kMaxModelBytes);
      const std::optional<std::string> model = unescape_bytes(in.string(expected));
      if (!model || model->empty() || model->size() > kMaxModelBytes) in.fail_at(at, expected, in.describe_at(at));
      out.model = *model;
      has_model = true;
    } else if (key == "frames") {
      const std::size_t at = in.offset();
      in.enter_array("an array of frames");
      out.frames.clear();
      double previous_time = 0;
      while (in.next_element()) {
        if (out.frames.size() == kMaxKeypointFrames)
          in.fail_at(at, fmt::format("at most {} frames", kMaxKeypointFrames), "more");
        if (in.null()) {
          out.frames.emplace_back();
          continue;
        }
        out.frames.push_back(read_landmark_frame(in, previous_time));
        previous_time = out.frames.back()->time;
      }
      has_frames = true;
    } else {
      in.skip();
    }
  }
  if (!has_width) fail_missing(in, root_at, "width");
  if (!has_height) fail_missing(in, root_at, "height");
  if (!has_fps) fail_missing(in, root_at, "fps");
  if (!has_model) fail_missing(in, root_at, "model");
  if (!has_frames) fail_missing(in, root_at, "frames");
  return out;
}

KeypointsFormat guess_format(JsonCursor& in) {
  const Kind kind = in.peek();
  if (kind == Kind::array) return KeypointsFormat::coco;
  if (kind == Kind::object) {
    in.enter_object("");
    std::string key;
    while (in.next_key(key)) {
      if (key == "people") return KeypointsFormat::openpose;
      if (key == "frames") return KeypointsFormat::mediapipe;
      if (key == "instance_info") return KeypointsFormat::coco;
      in.skip();
    }
    in.restart();
  }
  in.fail_at(in.offset(),
             "keypoints: a COCO results list, or an object with \"instance_info\" (MMPose), "
             "\"people\" (OpenPose) or \"frames\" (landmarks)",
             kind == Kind::object ? "an object with none of them" : in.describe_at(in.offset()));
}

void check_options(const KeypointsOptions& options) {
  if (!(options.fps > 0 && options.fps <= kMaxKeypointFps) || options.width < 0 ||
      options.width > kMaxKeypointImageSide || options.height < 0 || options.height > kMaxKeypointImageSide)
    throw std::invalid_argument(
        fmt::format("keypoints: options out of range ({}x{} at {} fps)", options.width, options.height, options.fps));
}

LandmarkSequence parse_with(JsonCursor& in, KeypointsFormat format, const KeypointsOptions& options) {
  switch (format) {
    case KeypointsFormat::coco:
      return in.peek() == Kind::object ? read_mmpose(in, options) : read_coco_results(in, options);
    case KeypointsFormat::openpose: {
      LandmarkSequence out{options.width, options.height, options.fps, "openpose", {}};
      out.frames.push_back(read_openpose_frame(in, 0.0));
      return out;
    }
    case KeypointsFormat::mediapipe: return read_landmarks(in);
  }
  throw std::invalid_argument("keypoints: unknown format");
}

// Why the reader would refuse `s`, or "".
std::string landmarks_problem(const LandmarkSequence& s) {
  if (s.width < 0 || s.width > kMaxKeypointImageSide || s.height < 0 || s.height > kMaxKeypointImageSide)
    return fmt::format("an image of {}x{}", s.width, s.height);
  if (!(s.fps > 0 && s.fps <= kMaxKeypointFps)) return fmt::format("a frame rate of {}", s.fps);
  if (s.model.empty() || s.model.size() > kMaxModelBytes)
    return fmt::format("a model name of {} bytes", s.model.size());
  if (s.frames.size() > kMaxKeypointFrames) return fmt::format("{} frames", s.frames.size());
  double previous = 0;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const auto& f = s.frames[i];
    if (!f) continue;
    if (!(std::isfinite(f->time) && f->time >= previous)) return fmt::format("frame {}: time {}", i, f->time);
    previous = f->time;
    if (!(f->score >= 0 && f->score <= 1)) return fmt::format("frame {}: score {}", i, f->score);
    for (const ImageLandmark& l : f->image)
      if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z) ||
          !(l.visibility >= 0 && l.visibility <= 1))
        return fmt::format("frame {}: a landmark ({}, {}, {}, {})", i, l.x, l.y, l.z, l.visibility);
    if (f->world)
      for (const Eigen::Vector3f& p : *f->world)
        if (!p.allFinite()) return fmt::format("frame {}: a world point ({}, {}, {})", i, p.x(), p.y(), p.z());
  }
  return "";
}

}  // namespace

std::optional<KeypointsFormat> parse_keypoints_format(std::string_view name) {
  if (name == "coco") return KeypointsFormat::coco;
  if (name == "openpose") return KeypointsFormat::openpose;
  if (name == "mediapipe") return KeypointsFormat::mediapipe;
  return std::nullopt;
}

std::string_view keypoints_format_name(KeypointsFormat format) {
  switch (format) {
    case KeypointsFormat::coco: return "coco";
    case KeypointsFormat::openpose: return "openpose";
    case KeypointsFormat::mediapipe: return "mediapipe";
  }
  return "";
}

KeypointsFormat guess_keypoints_format(std::string_view text, std::string_view file) {
  JsonCursor in(text, std::string(file));
  return guess_format(in);
}

LandmarkSequence parse_keypoints(std::string_view text, std::string_view file, const KeypointsOptions& options) {
  check_options(options);
  JsonCursor in(text, std::string(file));
  KeypointsFormat format;
  if (options.format) {
    format = *options.format;
  } else {
    format = guess_format(in);
    in.restart();
  }
  return parse_with(in, format, options);
}

LandmarkSequence read_keypoints(const std::filesystem::path& path, const KeypointsOptions& options) {
  check_options(options);
  std::error_code error;
  if (!std::filesystem::is_directory(path, error))
    return parse_keypoints(read_file(path, kMaxKeypointFileBytes), path.string(), options);
  if (options.format && *options.format != KeypointsFormat::openpose)
    throw InputError(fmt::format("{}: expected a {} keypoints file, found a folder (folders hold OpenPose frames)",
                                 path.string(), keypoints_format_name(*options.format)));
  const std::vector<std::filesystem::path> files = list_folder(
      path,
      [](const std::filesystem::path& file) {
        const std::string name = file.filename().string();
        return name.size() > 15 && name.ends_with("_keypoints.json");
      },
      kMaxKeypointFrames, "frames", "OpenPose frames (NAME_keypoints.json)");
  LandmarkSequence out{options.width, options.height, options.fps, "openpose", {}};
  out.frames.reserve(files.size());
  for (const std::filesystem::path& file : files) {
    const std::string text = read_file(file, kMaxOpenPoseFrameBytes);
    JsonCursor in(text, file.string());
    out.frames.push_back(read_openpose_frame(in, static_cast<double>(out.frames.size()) / options.fps));
  }
  return out;
}

std::string format_landmarks(const LandmarkSequence& s) {
  if (const std::string problem = landmarks_problem(s); !problem.empty())
    throw std::invalid_argument("format_landmarks: " + problem);
  fmt::memory_buffer out;
  const auto put = std::back_inserter(out);
  fmt::format_to(put, "{{\"width\": {}, \"height\": {}, \"fps\": {}, \"model\": {},\n \"frames\": [", s.width, s.height,
                 s.fps, nlohmann::json(escape_bytes(s.model)).dump());
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    fmt::format_to(put, "{}\n  ", i == 0 ? "" : ",");
    const auto& f = s.frames[i];
    if (!f) {
      fmt::format_to(put, "null");
      continue;
    }
    // fmt writes the shortest decimal that reads back to the same float or double.
    fmt::format_to(put, "{{\"t\": {}, \"score\": {}, \"image\": [", f->time, f->score);
    for (std::size_t j = 0; j < f->image.size(); ++j) {
      const ImageLandmark& l = f->image[j];
      fmt::format_to(put, "{}[{}, {}, {}, {}]", j == 0 ? "" : ", ", l.x, l.y, l.z, l.visibility);
    }
    fmt::format_to(put, "]");
    if (f->world) {
      fmt::format_to(put, ", \"world\": [");
      for (std::size_t j = 0; j < f->world->size(); ++j) {
        const Eigen::Vector3f& p = (*f->world)[j];
        fmt::format_to(put, "{}[{}, {}, {}]", j == 0 ? "" : ", ", p.x(), p.y(), p.z());
      }
      fmt::format_to(put, "]");
    }
    fmt::format_to(put, "}}");
  }
  fmt::format_to(put, "\n ]}}\n");
  return fmt::to_string(out);
}

void write_landmarks(const std::filesystem::path& path, const LandmarkSequence& sequence) {
  write_file_atomically(path, format_landmarks(sequence));
}

}  // namespace marionette
