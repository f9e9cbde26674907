#include "marionette/io/keypoints_file.hpp"

#include <bit>
#include <cstring>
#include <random>
#include <stdexcept>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/io/file.hpp"
#include "support/input_error.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

using testing::input_error_of;
using testing::test_data;

std::size_t index(BodyLandmark landmark) { return static_cast<std::size_t>(landmark); }

std::string error_of(std::string_view text, const KeypointsOptions& options = {}) {
  return input_error_of([&] { parse_keypoints(text, "bad.json", options); });
}

// "n, n, ..." `count` times.
std::string numbers(std::size_t count, std::string_view n = "1") {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += fmt::format("{}{}", i ? ", " : "", n);
  return out;
}

TEST(KeypointsFile, NamesItsFormats) {
  for (KeypointsFormat f : {KeypointsFormat::coco, KeypointsFormat::openpose, KeypointsFormat::mediapipe})
    EXPECT_EQ(parse_keypoints_format(keypoints_format_name(f)), f);
  EXPECT_EQ(parse_keypoints_format("body25"), std::nullopt);
}

TEST(KeypointsFile, ReadsCocoResultsKeepingTheBestPersonPerImage) {
  KeypointsOptions options;
  options.width = 640, options.height = 480, options.fps = 10;
  const LandmarkSequence s = read_keypoints(test_data("keypoints/coco_results.json"), options);
  EXPECT_EQ(s.model, "coco");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.fps, 10);
  ASSERT_EQ(s.frames.size(), 3u);  // image ids 1 to 3; nobody in image 2
  ASSERT_TRUE(s.frames[0]);
  EXPECT_FALSE(s.frames[1]);
  ASSERT_TRUE(s.frames[2]);
  // Image 1: the person of score 0.9 (keypoint j at (100 + j, 200 + j), score 0.5 + j / 100); the score 0.99
  // belongs to category 2, no person.
  const LandmarkFrame& f = *s.frames[0];
  EXPECT_FLOAT_EQ(f.score, 0.9f);
  EXPECT_EQ(f.time, 0.0);
  EXPECT_FALSE(f.world);
  for (int j = 0; j < 17; ++j) {
    const ImageLandmark& l = f.image[index(kCocoKeypointLandmarks[static_cast<std::size_t>(j)])];
    EXPECT_EQ(l.x, static_cast<float>(100 + j)) << j;
    EXPECT_EQ(l.y, static_cast<float>(200 + j)) << j;
    EXPECT_EQ(l.z, 0.0f);
    EXPECT_FLOAT_EQ(l.visibility, 0.5f + static_cast<float>(j) / 100.0f) << j;
  }
  EXPECT_EQ(f.image[index(BodyLandmark::left_shoulder)].x, 105.0f);  // COCO's 5
  EXPECT_EQ(f.image[index(BodyLandmark::right_ankle)].x, 116.0f);    // COCO's 16
  for (BodyLandmark missing : {BodyLandmark::left_eye_inner, BodyLandmark::mouth_left, BodyLandmark::left_pinky,
                               BodyLandmark::left_heel, BodyLandmark::right_foot_index})
    EXPECT_EQ(f.image[index(missing)].visibility, 0.0f);
  EXPECT_EQ(s.frames[2]->score, 1.0f);  // 1.7, clamped
  EXPECT_DOUBLE_EQ(s.frames[2]->time, 0.2);
  EXPECT_EQ(s.frames[2]->image[index(BodyLandmark::nose)].x, 300.0f);
}

TEST(KeypointsFile, ReadsMmposePredictions) {
  const LandmarkSequence s = read_keypoints(test_data("keypoints/mmpose_video.json"));
  EXPECT_EQ(s.model, "coco");
  EXPECT_EQ(s.fps, 30);  // the default
  ASSERT_EQ(s.frames.size(), 3u);
  ASSERT_TRUE(s.frames[0]);
  EXPECT_FALSE(s.frames[1]);  // no instances
  ASSERT_TRUE(s.frames[2]);
  EXPECT_FLOAT_EQ(s.frames[0]->score, 0.8f);  // the better box
  const ImageLandmark& shoulder = s.frames[0]->image[index(BodyLandmark::left_shoulder)];
  EXPECT_EQ(shoulder.x, 55.0f);
  EXPECT_EQ(shoulder.y, 105.0f);
  EXPECT_FLOAT_EQ(shoulder.visibility, 0.9f);
  EXPECT_EQ(s.frames[2]->image[index(BodyLandmark::nose)].x, 90.0f);

  // One image: instance_info holds the instances themselves; without bbox_score, the keypoints' mean.
  const std::string image = fmt::format(
      "{{\"instance_info\": [{{\"keypoints\": [{}], \"keypoint_scores\": [{}]}}, {{\"keypoints\": [{}], "
      "\"keypoint_scores\": [{}]}}]}}",
      numbers(17, "[1, 2]"), numbers(17, "0.25"), numbers(17, "[3, 4]"), numbers(17, "0.5"));
  const LandmarkSequence one = parse_keypoints(image, "image.json");
  ASSERT_EQ(one.frames.size(), 1u);
  ASSERT_TRUE(one.frames[0]);
  EXPECT_FLOAT_EQ(one.frames[0]->score, 0.5f);
  EXPECT_EQ(one.frames[0]->image[0].x, 3.0f);
}

TEST(KeypointsFile, ReadsAFolderOfOpenPoseFrames) {
  KeypointsOptions options;
  options.fps = 25;
  const LandmarkSequence s = read_keypoints(test_data("keypoints/openpose"), options);
  EXPECT_EQ(s.model, "openpose");
  ASSERT_EQ(s.frames.size(), 3u);  // notes.txt is no frame
  ASSERT_TRUE(s.frames[0]);
  EXPECT_FALSE(s.frames[1]);  // "people": []
  ASSERT_TRUE(s.frames[2]);
  EXPECT_DOUBLE_EQ(s.frames[2]->time, 2.0 / 25);
  // Keypoint j at (100 + j, 200 + j), confidence 0.8; the small toes (20, 23) have confidence 0.
  const LandmarkFrame& f = *s.frames[0];
  EXPECT_FLOAT_EQ(f.score, 0.8f * 23 / 25);
  for (int j = 0; j < 25; ++j) {
    const auto landmark = kBody25KeypointLandmarks[static_cast<std::size_t>(j)];
    if (!landmark) continue;
    const ImageLandmark& l = f.image[index(*landmark)];
    EXPECT_EQ(l.x, static_cast<float>(100 + j)) << j;
    EXPECT_EQ(l.y, static_cast<float>(200 + j)) << j;
    EXPECT_FLOAT_EQ(l.visibility, 0.8f) << j;
  }
  EXPECT_EQ(f.image[index(BodyLandmark::right_shoulder)].x, 102.0f);    // BODY_25's 2
  EXPECT_EQ(f.image[index(BodyLandmark::left_eye)].x, 116.0f);          // 16
  EXPECT_EQ(f.image[index(BodyLandmark::left_foot_index)].x, 119.0f);   // LBigToe
  EXPECT_EQ(f.image[index(BodyLandmark::left_heel)].x, 121.0f);         // LHeel
  EXPECT_EQ(f.image[index(BodyLandmark::right_foot_index)].x, 122.0f);  // RBigToe
  EXPECT_EQ(f.image[index(BodyLandmark::right_heel)].x, 124.0f);        // RHeel
  for (BodyLandmark missing : {BodyLandmark::mouth_left, BodyLandmark::left_index, BodyLandmark::left_eye_outer})
    EXPECT_EQ(f.image[index(missing)].visibility, 0.0f);
  // Frame 2: of two people, the more confident (base 200, confidence 0.6).
  EXPECT_EQ(s.frames[2]->image[index(BodyLandmark::right_wrist)].x, 204.0f);
  EXPECT_FLOAT_EQ(s.frames[2]->image[index(BodyLandmark::right_wrist)].visibility, 0.6f);

  // One frame's file on its own.
  const LandmarkSequence one = read_keypoints(test_data("keypoints/openpose/clip_000000000002_keypoints.json"));
  ASSERT_EQ(one.frames.size(), 1u);
  EXPECT_EQ(one.frames[0]->image[index(BodyLandmark::nose)].x, 200.0f);
}

TEST(KeypointsFile, GuessesTheFormatFromTheContent) {
  EXPECT_EQ(guess_keypoints_format(" [] ", "f"), KeypointsFormat::coco);
  EXPECT_EQ(guess_keypoints_format("{\"meta_info\": {}, \"instance_info\": []}", "f"), KeypointsFormat::coco);
  EXPECT_EQ(guess_keypoints_format("{\"version\": 1.3, \"people\": []}", "f"), KeypointsFormat::openpose);
  EXPECT_EQ(guess_keypoints_format("{\"fps\": 30, \"frames\": []}", "f"), KeypointsFormat::mediapipe);
  EXPECT_EQ(guess_keypoints_format("\xEF\xBB\xBF{\"people\": []}", "f"), KeypointsFormat::openpose);  // a BOM
  EXPECT_EQ(parse_keypoints("\xEF\xBB\xBF{\"people\": []}", "f").frames.size(), 1u);
  EXPECT_EQ(error_of("\n {\"version\": 1.3, \"persons\": []}"),
            "bad.json:2:2: expected keypoints: a COCO results list, or an object with \"instance_info\" (MMPose), "
            "\"people\" (OpenPose) or \"frames\" (landmarks), found an object with none of them");
  EXPECT_EQ(error_of("42"),
            "bad.json:1:1: expected keypoints: a COCO results list, or an object with "
            "\"instance_info\" (MMPose), \"people\" (OpenPose) or \"frames\" (landmarks), found 42 (number)");
  // A given format is not second-guessed.
  KeypointsOptions options;
  options.format = KeypointsFormat::openpose;
  EXPECT_EQ(error_of("[]", options),
            "bad.json:1:1: expected an OpenPose frame {\"version\": V, \"people\": [...]}, found an array of 0");
  EXPECT_EQ(parse_keypoints("[]", "empty.json").frames.size(), 0u);  // nobody anywhere
}

TEST(KeypointsFile, ReadsOurLandmarksFile) {
  const LandmarkSequence s = read_keypoints(test_data("keypoints/landmarks.json"));
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.fps, 25);
  EXPECT_EQ(s.model, "full");
  ASSERT_EQ(s.frames.size(), 3u);
  ASSERT_TRUE(s.frames[0]);
  EXPECT_FALSE(s.frames[1]);
  ASSERT_TRUE(s.frames[2]);
  EXPECT_FLOAT_EQ(s.frames[0]->score, 0.96f);
  const ImageLandmark& l = s.frames[0]->image[5];
  EXPECT_EQ(l.x, 105.0f);
  EXPECT_EQ(l.y, 202.5f);
  EXPECT_EQ(l.z, -1.25f);
  EXPECT_EQ(l.visibility, 0.5f);
  ASSERT_TRUE(s.frames[0]->world);
  EXPECT_FLOAT_EQ((*s.frames[0]->world)[10].x(), 0.1f);
  EXPECT_FLOAT_EQ((*s.frames[0]->world)[10].y(), -0.2f);
  EXPECT_FALSE(s.frames[2]->world);
  EXPECT_DOUBLE_EQ(s.frames[2]->time, 0.08);
}

// Awkward floats: any bit pattern of a finite float in a range, the extremes, -0.
float awkward(std::mt19937& rng, float low, float high) {
  for (;;) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    if (std::isfinite(v) && v >= low && v <= high) return v;
  }
}

TEST(KeypointsFile, RoundTripsExactly) {
  std::mt19937 rng(7);
  LandmarkSequence s{1920, 1080, 29.97002997002997, "heavy\\\xff", {}};
  for (int i = 0; i < 20; ++i) {
    if (i % 5 == 3) {
      s.frames.emplace_back();
      continue;
    }
    LandmarkFrame f;
    f.time = i / s.fps;
    f.score = awkward(rng, 0, 1);
    for (ImageLandmark& l : f.image)
      l = {awkward(rng, -1e30f, 1e30f), awkward(rng, -5000, 5000), awkward(rng, -1, 1), awkward(rng, 0, 1)};
    if (i % 2 == 0) {
      auto& world = f.world.emplace();
      for (Eigen::Vector3f& p : world) p = {awkward(rng, -2, 2), -0.0f, std::numeric_limits<float>::denorm_min()};
    }
    s.frames.push_back(f);
  }
  s.frames[0]->image[0].x = std::numeric_limits<float>::max();
  s.frames[0]->image[1].x = std::numeric_limits<float>::lowest();
  const testing::TempDir dir;
  write_landmarks(dir.path() / "out.json", s);
  const LandmarkSequence back = read_keypoints(dir.path() / "out.json");
  EXPECT_EQ(back.width, s.width);
  EXPECT_EQ(back.height, s.height);
  EXPECT_EQ(back.fps, s.fps);
  EXPECT_EQ(back.model, s.model);
  ASSERT_EQ(back.frames.size(), s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ASSERT_EQ(back.frames[i].has_value(), s.frames[i].has_value()) << i;
    if (!s.frames[i]) continue;
    const LandmarkFrame &a = *s.frames[i], &b = *back.frames[i];
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.score, b.score);
    // Bit for bit: memcmp tells -0 from 0.
    EXPECT_EQ(std::memcmp(a.image.data(), b.image.data(), sizeof(a.image)), 0) << i;
    ASSERT_EQ(a.world.has_value(), b.world.has_value());
    if (!a.world) continue;
    for (std::size_t j = 0; j < a.world->size(); ++j)
      EXPECT_EQ(std::memcmp((*a.world)[j].data(), (*b.world)[j].data(), 12), 0) << i << " " << j;
  }
  EXPECT_EQ(format_landmarks(back), read_file(dir.path() / "out.json"));
}

TEST(KeypointsFile, WritesOnlyWhatItCanRead) {
  LandmarkSequence s{640, 480, 30, "full", {LandmarkFrame{}}};
  EXPECT_NO_THROW(format_landmarks(s));
  s.frames[0]->image[3].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(format_landmarks(s), std::invalid_argument);
  s.frames[0]->image[3].y = 0;
  s.frames[0]->image[3].visibility = 1.5f;
  EXPECT_THROW(format_landmarks(s), std::invalid_argument);
  s.frames[0]->image[3].visibility = 1;
  s.fps = 0;
  EXPECT_THROW(format_landmarks(s), std::invalid_argument);
  s.fps = 30;
  s.model.clear();
  EXPECT_THROW(format_landmarks(s), std::invalid_argument);
}

TEST(KeypointsFile, RefusesBrokenJsonWithItsPlace) {
  EXPECT_EQ(error_of("[{\"image_id\": 1,\n  ]").substr(0, 30), "bad.json:2:3: expected JSON, f");
  EXPECT_EQ(error_of("[{\"image_id\": 1e999}]"),
            "bad.json:1:15: expected a number in the range of a double, found \"1e999\"");
  EXPECT_EQ(error_of(fmt::format("[{}]", std::string(600, '['))).substr(0, 57),
            "bad.json:1:513: expected at most 512 levels of nesting, f");
}

TEST(KeypointsFile, RefusesWrongCocoResultsWithTheirPlace) {
  EXPECT_EQ(error_of("[\n {\"image_id\": 1, \"keypoints\": [1, 2, 3], \"score\": 1}\n]"),
            "bad.json:2:31: expected an array of 51 numbers (17 keypoints x [x, y, score]), found an array of 3");
  EXPECT_EQ(error_of(fmt::format("[{{\"image_id\": 1, \"keypoints\": [{}], \"score\": 1}}]", numbers(52))),
            "bad.json:1:31: expected an array of 51 numbers (17 keypoints x [x, y, score]), found an array of 52");
  EXPECT_EQ(error_of(fmt::format("[{{\"image_id\": 1, \"keypoints\": [\"x\", {}], \"score\": 1}}]", numbers(50))),
            "bad.json:1:32: expected a number, found the string \"x\"");
  EXPECT_EQ(error_of(fmt::format("[{{\"image_id\": 1, \"keypoints\": [{}, 1e39], \"score\": 1}}]", numbers(50))),
            fmt::format("bad.json:1:{}: expected a number in the range of a float, found 1e39 (number)", 32 + 50 * 3));
  EXPECT_EQ(error_of("[{\"image_id\": 1, \"score\": 1}]"),
            "bad.json:1:2: expected a field \"keypoints\", found an object without it");
  EXPECT_EQ(error_of(fmt::format("[{{\"image_id\": -1, \"keypoints\": [{}], \"score\": 1}}]", numbers(51))),
            "bad.json:1:15: expected an image id (an integer from 0), found -1 (number)");
  EXPECT_EQ(error_of(fmt::format("[{{\"image_id\": 2.5, \"keypoints\": [{}], \"score\": 1}}]", numbers(51))),
            "bad.json:1:15: expected an image id (an integer from 0), found 2.5 (number)");
  EXPECT_EQ(error_of("[3]"),
            "bad.json:1:2: expected a COCO result {\"image_id\": N, \"category_id\": 1, \"keypoints\": [x, y, score] x "
            "17, \"score\": S}, found 3 (number)");
  // Ids spanning more frames than a file may hold, at the entry that widens the span too far.
  const std::string person = fmt::format("\"keypoints\": [{}], \"score\": 1", numbers(51));
  EXPECT_EQ(
      error_of(fmt::format("[{{\"image_id\": 0, {0}}},\n{{\"image_id\": {1}, {0}}}]", person, kMaxKeypointFrames)),
      fmt::format("bad.json:2:1: expected image ids that span at most {0} frames, found ids 0 to {0}",
                  kMaxKeypointFrames));
  std::string crowd = "[";
  for (std::size_t i = 0; i <= kMaxKeypointPeople; ++i)
    crowd += fmt::format("{}{{\"image_id\": 7, {}}}", i ? ",\n" : "", person);
  EXPECT_EQ(error_of(crowd + "]"), fmt::format("bad.json:{}:1: expected at most {} people in image 7, found more",
                                               kMaxKeypointPeople + 1, kMaxKeypointPeople));
}

TEST(KeypointsFile, RefusesWrongOpenPoseAndMmposeWithTheirPlace) {
  EXPECT_EQ(error_of(fmt::format("{{\"people\": [{{\"pose_keypoints_2d\": [{}]}}]}}", numbers(54))),
            "bad.json:1:35: expected an array of 75 numbers (BODY_25: 25 keypoints x [x, y, c]), found an array of 54");
  EXPECT_EQ(error_of("{\"people\": [{\"face_keypoints_2d\": []}]}"),
            "bad.json:1:13: expected a field \"pose_keypoints_2d\", found an object without it");
  EXPECT_EQ(error_of("{\"people\": {}}"), "bad.json:1:12: expected an array of people, found an object");
  EXPECT_EQ(error_of(fmt::format("{{\"instance_info\": [{{\"keypoints\": [{}, [1]], \"keypoint_scores\": []}}]}}",
                                 numbers(16, "[1, 2]"))),
            fmt::format("bad.json:1:{}: expected a keypoint [x, y], found an array of 1", 35 + 16 * 8));
  EXPECT_EQ(error_of(fmt::format("{{\"instance_info\": [{{\"frame_id\": 1, \"instances\": []}}, {{\"keypoints\": "
                                 "[{}], \"keypoint_scores\": [{}]}}]}}",
                                 numbers(17, "[1, 2]"), numbers(17))),
            "bad.json:1:54: expected a frame {\"frame_id\": N, \"instances\": [...]}, as the first entry is, found an "
            "instance");
}

TEST(KeypointsFile, RefusesWrongLandmarksWithTheirPlace) {
  const std::string image = fmt::format("[{}]", numbers(33, "[1, 2, 3, 1]"));
  const auto file = [](std::string_view frames) {
    return fmt::format("{{\"width\": 4, \"height\": 4, \"fps\": 30, \"model\": \"full\",\n\"frames\": [{}]}}", frames);
  };
  EXPECT_NO_THROW(parse_keypoints(file(fmt::format("{{\"t\": 0, \"score\": 1, \"image\": {}}}", image)), "ok.json"));
  EXPECT_EQ(error_of(file(fmt::format("{{\"t\": 0, \"score\": 1, \"image\": [[1, 2, 3, 1.5], {}]}}",
                                      numbers(32, "[0, 0, 0, 0]")))),
            "bad.json:2:53: expected a visibility from 0 to 1, found 1.5 (number)");
  EXPECT_EQ(error_of(file(fmt::format("{{\"t\": 0, \"score\": 1, \"image\": [{}]}}", numbers(32, "[1, 2, 3, 1]")))),
            "bad.json:2:42: expected an array of 33 landmarks [x, y, z, visibility], found an array of 32");
  EXPECT_EQ(error_of(file(fmt::format("{{\"t\": 1, \"score\": 1, \"image\": {0}}},\nnull, {{\"t\": 0.5, \"score\": 1, "
                                      "\"image\": {0}}}",
                                      image))),
            "bad.json:3:13: expected a time in seconds from 1, found 0.5 (number)");
  EXPECT_EQ(error_of(file(fmt::format("{{\"t\": 0, \"score\": 1, \"image\": {}, \"world\": [[1, 2, 3]]}}", image))),
            fmt::format("bad.json:2:{}: expected an array of 33 points [x, y, z] in metres, found an array of 1",
                        53 + image.size()));
  EXPECT_EQ(error_of(file("{\"t\": 0}")), "bad.json:2:12: expected a field \"score\", found an object without it");
  EXPECT_EQ(error_of("{\"width\": 4, \"height\": 4.5, \"fps\": 30, \"model\": \"full\", \"frames\": []}"),
            "bad.json:1:24: expected a size in pixels from 0 to 65536, found 4.5 (number)");
  EXPECT_EQ(error_of("{\"width\": 4, \"height\": 4, \"fps\": 0, \"model\": \"full\", \"frames\": []}"),
            "bad.json:1:34: expected a frame rate above 0 and at most 1000, found 0 (number)");
  EXPECT_EQ(error_of("{\"width\": 4, \"height\": 4, \"fps\": 30, \"frames\": []}"),
            "bad.json:1:1: expected a field \"model\", found an object without it");
}

TEST(KeypointsFile, RefusesFoldersThatHoldNoFrames) {
  const testing::TempDir dir;
  EXPECT_EQ(input_error_of([&] { read_keypoints(dir.path()); }),
            fmt::format("{}: expected OpenPose frames (NAME_keypoints.json), found none", dir.path().string()));
  KeypointsOptions options;
  options.format = KeypointsFormat::coco;
  EXPECT_EQ(input_error_of([&] { read_keypoints(dir.path(), options); }),
            fmt::format("{}: expected a coco keypoints file, found a folder (folders hold OpenPose frames)",
                        dir.path().string()));
  write_file_atomically(dir.path() / "a_keypoints.json", "{\"people\": [}");
  EXPECT_EQ(input_error_of([&] {
              read_keypoints(dir.path());
            }).rfind(dir.path().string() + "/a_keypoints.json:1:13: expected JSON", 0),
            0u);
  options.fps = 0;
  EXPECT_THROW(read_keypoints(dir.path(), options), std::invalid_argument);
}

}  // namespace
}  // namespace marionette
