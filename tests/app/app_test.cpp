// The real app in a real window: each test starts its own Xvfb (Mesa's llvmpipe draws), runs `marionette view`
// in it, drives it with real input events (xdotool, through XTEST) and real file drops (xdnd_drop, an XDND
// source), and checks screenshots of the window (ImageMagick's import). Skipped where Xvfb, xdotool or
// ImageMagick is missing; failed then when CI=true.
#include <poll.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/math/transform.hpp"
#include "marionette/project/project.hpp"
#include "render_test_support.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::changed_fraction;
using testing::TempDir;

constexpr int kWidth = 960, kHeight = 640;

std::optional<fs::path> find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  for (std::string_view rest = path != nullptr ? path : ""; !rest.empty();) {
    const std::size_t colon = std::min(rest.find(':'), rest.size());
    const fs::path candidate = fs::path(rest.substr(0, colon)) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    rest.remove_prefix(std::min(colon + 1, rest.size()));
  }
  return std::nullopt;
}

// Xvfb on a display number it picks itself (-displayfd), killed with the object.
class Xvfb {
 public:
  Xvfb() {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp", "-noreset",
               static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    char c = 0;
    while (::poll(&p, 1, 10000) > 0 && ::read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    ::close(fds[0]);
    if (number.empty()) throw std::runtime_error("Xvfb did not start");
    display_ = ":" + number;
  }
  ~Xvfb() {
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

class App : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* tool : {"Xvfb", "xdotool", "import"})
      if (!find_program(tool)) {
        if (testing::running_in_ci()) FAIL() << tool << " is not installed (scripts/setup.sh installs it)";
        GTEST_SKIP() << tool << " is not installed; scripts/setup.sh installs it";
      }
    xvfb_.emplace();
  }

  void TearDown() override {
    if (app_ > 0) {
      ::kill(app_, SIGTERM);
      ::waitpid(app_, nullptr, 0);
    }
  }

  std::vector<std::string> env() const {
    return {"DISPLAY=" + xvfb_->display(), "XDG_CONFIG_HOME=" + dir_.path().string()};
  }

  // Starts the app and waits for its window; the pointer rests in it, so that keys go there.
  void start(std::vector<std::string> args) {
    args.insert(args.begin(), {testing::marionette_bin(), "view"});
    args.insert(args.end(), {"--size", std::to_string(kWidth) + "x" + std::to_string(kHeight)});
    app_ = testing::spawn(args, env(), dir_ / "app.out", dir_ / "app.err");
    for (auto deadline = std::chrono::steady_clock::now() + 60s; window_.empty();) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no window; stderr: " << app_err();
      std::this_thread::sleep_for(100ms);
      const testing::Result r = xdotool({"search", "--name", "^Marionette"});
      if (r.code == 0 && !r.out.empty()) window_ = r.out.substr(0, r.out.find('\n'));
    }
    xdotool({"mousemove", std::to_string(kWidth / 2 + 150), std::to_string(kHeight / 2)});
    // The title names the file once frames are drawn: keys sent before that (a slow start under ASan) can
    // reach a window that is not mapped yet, and be lost.
    wait_for_title("Marionette - ");
  }

  testing::Result xdotool(std::vector<std::string> args) const {
    args.insert(args.begin(), "xdotool");
    return testing::run(args, env());
  }

  void keys(const std::vector<std::string>& names) const {
    std::vector<std::string> args = {"key", "--delay", "40"};
    args.insert(args.end(), names.begin(), names.end());
    xdotool(args);
  }

  // Holds a key down for a while: Dear ImGui 1.86 polls key state once a frame, so a press and release
  // within one (slow) frame would never reach a text field.
  void hold(const std::string& key) const {
    xdotool({"keydown", key});
    std::this_thread::sleep_for(300ms);
    xdotool({"keyup", key});
  }

  std::string title() const { return xdotool({"getwindowname", window_}).out; }

  void wait_for_title(const std::string& part) const {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (title().find(part) == std::string::npos && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(50ms);
    EXPECT_NE(title().find(part), std::string::npos) << "title \"" << title() << "\"; stderr: " << app_err();
  }

  Image screenshot() const {
    const fs::path file = dir_ / "screen.png";
    const testing::Result r = testing::run({"import", "-window", window_, file.string()}, env());
    EXPECT_EQ(r.code, 0) << r.err;
    return testing::read_png(file);
  }

  // The window once two screenshots in a row agree: the app has drawn what the last input asked for. Only
  // with the panels hidden and playback paused, where nothing else changes.
  Image settled() const {
    Image last = screenshot();
    for (auto deadline = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < deadline;) {
      std::this_thread::sleep_for(250ms);
      Image next = screenshot();
      if (changed_fraction(last, next, 0) == 0.0) return next;
      last = std::move(next);
    }
    return last;
  }

  // The settled picture after input that changes it: a slow app (ASan, a loaded machine) shows the change a
  // few frames late, and two equal screenshots before it would pass for settled.
  Image settled_change(const Image& before) const {
    for (auto deadline = std::chrono::steady_clock::now() + 20s; std::chrono::steady_clock::now() < deadline;) {
      if (changed_fraction(before, screenshot(), 0) > 0.0) break;
      std::this_thread::sleep_for(100ms);
    }
    return settled();
  }

  // Paused, panels hidden, in `view` (1-5): only the scene left to compare.
  Image still(const std::string& view, const std::string& title_part) const {
    keys({view});
    wait_for_title(title_part);
    return settled();
  }

  void pause_and_hide_panels() const { keys({"space", "Tab"}); }

  std::string app_err() const { return fs::exists(dir_ / "app.err") ? read_file(dir_ / "app.err") : ""; }
  bool app_running() const { return ::waitpid(app_, nullptr, WNOHANG) == 0; }
  // The app's wait status once it has quit (within 30 s; -1 if it has not), and the app forgotten.
  int wait_for_exit() {
    int status = -1;
    for (auto deadline = std::chrono::steady_clock::now() + 30s;
         ::waitpid(app_, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < deadline;)
      std::this_thread::sleep_for(100ms);
    app_ = -1;
    return status;
  }

  int drop(const fs::path& file) const {
    return testing::run({MARIONETTE_XDND_DROP, window_, std::to_string(kWidth / 2), std::to_string(kHeight / 2),
                         fs::absolute(file).string()},
                        env())
        .code;
  }

  TempDir dir_;
  std::optional<Xvfb> xvfb_;
  pid_t app_ = -1;
  std::string window_;
};

TEST_F(App, NumberKeysSwitchBetweenTheSkeletonAndCpuAndGpuSkinning) {
  start({"builtin:"});
  pause_and_hide_panels();
  const Image skeleton = still("1", "- skeleton");
  const Image cpu_lbs = still("2", "- CPU LBS");
  const Image gpu_lbs = still("3", "- GPU LBS");
  const Image cpu_dqs = still("4", "- CPU DQS");
  const Image gpu_dqs = still("5", "- GPU DQS");
  EXPECT_GT(changed_fraction(skeleton, cpu_lbs), 0.05);
  EXPECT_GT(changed_fraction(skeleton, gpu_dqs), 0.05);
  // The same skin from either processor: a few pixels of rounding at most.
  EXPECT_LT(changed_fraction(cpu_lbs, gpu_lbs), 0.002);
  EXPECT_LT(changed_fraction(cpu_dqs, gpu_dqs), 0.002);
  keys({"c"});
  EXPECT_GT(changed_fraction(gpu_dqs, settled()), 0.05) << "C: weight colours";
}

TEST_F(App, RotatingTheSelectedJointMovesTheSkinAndResetGivesItBack) {
  start({"builtin:"});
  pause_and_hide_panels();
  const Image before = still("3", "- GPU LBS");
  keys({"w", "w", "w", "w", "w", "w", "w"});  // Hips, Spine, ... to LeftArm, the 8th joint
  keys({"Up", "Up", "Up", "Up", "Up", "Up", "Up", "Up", "Next", "Next", "Next", "Next"});  // +40 deg X, -20 deg Y
  const Image rotated = settled();
  EXPECT_GT(changed_fraction(before, rotated), 0.005);
  keys({"r"});
  EXPECT_LT(changed_fraction(before, settled()), 0.001);
}

// The selected joint is the one red point of the skeleton view (axes off).
std::optional<Eigen::Vector2d> red_point(const Image& image) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
      if (p[0] > 200 && p[1] < 60 && p[2] < 60) sum += Eigen::Vector2d(x, y), ++count;
    }
  if (count < 10) return std::nullopt;
  return sum / count;
}

TEST_F(App, ClickingAJointSelectsIt) {
  start({"builtin:"});
  pause_and_hide_panels();
  keys({"a"});  // no axes: their red would look like the selected joint
  const Image start_image = still("1", "- skeleton");
  const std::optional<Eigen::Vector2d> hips = red_point(start_image);
  ASSERT_TRUE(hips.has_value());
  keys({"w", "w", "w", "w", "w", "w", "w"});
  const Image other_image = settled_change(start_image);
  const std::optional<Eigen::Vector2d> other = red_point(other_image);
  ASSERT_TRUE(other.has_value());
  EXPECT_GT((*other - *hips).norm(), 10.0);
  xdotool({"mousemove", std::to_string(std::lround(hips->x())), std::to_string(std::lround(hips->y()))});
  xdotool({"click", "1"});
  const std::optional<Eigen::Vector2d> clicked = red_point(settled_change(other_image));
  ASSERT_TRUE(clicked.has_value());
  EXPECT_LT((*clicked - *hips).norm(), 3.0);
}

TEST_F(App, RightDraggingAHandMovesItByInverseKinematicsWhileAPinnedHeadHolds) {
  start({"builtin:"});
  pause_and_hide_panels();
  keys({"a"});  // no axes: their red would look like the selected joint
  const Image hips_image = still("1", "- skeleton");
  keys({"w", "w", "w", "w", "w"});  // Head, the 6th joint
  const Image head_image = settled_change(hips_image);
  const std::optional<Eigen::Vector2d> head = red_point(head_image);
  keys({"w", "w", "w", "w"});  // LeftHand, the 10th
  const Image hand_image = settled_change(head_image);
  const std::optional<Eigen::Vector2d> hand = red_point(hand_image);
  ASSERT_TRUE(head.has_value() && hand.has_value());
  const auto move = [&](const Eigen::Vector2d& p) {
    xdotool({"mousemove", std::to_string(std::lround(p.x())), std::to_string(std::lround(p.y()))});
  };
  move(*head);
  std::this_thread::sleep_for(200ms);
  keys({"p"});  // pins the joint under the cursor
  // Up and towards the body, in steps, so the app sees the drag.
  const Eigen::Vector2d goal = *hand + Eigen::Vector2d(-25.0, -45.0);
  move(*hand);
  std::this_thread::sleep_for(200ms);
  xdotool({"mousedown", "3"});
  for (int i = 1; i <= 10; ++i) {
    move(*hand + (goal - *hand) * (i / 10.0));
    std::this_thread::sleep_for(60ms);
  }
  std::this_thread::sleep_for(500ms);
  xdotool({"mouseup", "3"});
  const Image dragged_image = settled_change(hand_image);
  const std::optional<Eigen::Vector2d> dragged = red_point(dragged_image);  // the dragged joint is selected
  ASSERT_TRUE(dragged.has_value());
  EXPECT_GT((*dragged - *hand).norm(), 30.0);
  EXPECT_LT((*dragged - goal).norm(), 6.0) << "hand at " << dragged->transpose() << ", cursor at " << goal.transpose();
  keys({"q", "q", "q", "q"});  // back to Head
  const std::optional<Eigen::Vector2d> held = red_point(settled_change(dragged_image));
  ASSERT_TRUE(held.has_value());
  EXPECT_LT((*held - *head).norm(), 3.0);
}

// The timeline as a user keys a motion: K keys the pose at the playhead, the arrow keys turn the selected
// joint, Ctrl+S saves the keys beside the character's file, and the project reads back and bakes.
TEST_F(App, KeyedPosesSaveAsAProjectThatBakes) {
  const fs::path bvh = dir_ / "walker.bvh", project = dir_ / "walker.keys.json";
  ASSERT_EQ(testing::run_marionette({"convert", "builtin:", bvh.string()}).code, 0);
  start({bvh.string()});
  pause_and_hide_panels();
  wait_for_title("walker.bvh");
  keys({"k"});
  const Image keyed_image = settled();
  keys({"space"});  // play until the walk has visibly moved (however slow the frames), then pause
  for (auto deadline = std::chrono::steady_clock::now() + 20s;
       changed_fraction(keyed_image, screenshot()) == 0.0 && std::chrono::steady_clock::now() < deadline;)
    std::this_thread::sleep_for(100ms);
  keys({"space"});
  keys({"Up", "Up", "Up", "Up"});  // the Hips, 20 degrees about their second axis
  keys({"k", "ctrl+s"});
  for (auto deadline = std::chrono::steady_clock::now() + 20s;
       !fs::exists(project) && std::chrono::steady_clock::now() < deadline;)
    std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(project)) << app_err();
  const Project keyed = read_project(project);
  ASSERT_EQ(keyed.clip.keys.size(), 2u);
  const PoseKey& first = keyed.clip.keys[0];
  const PoseKey& second = keyed.clip.keys[1];
  EXPECT_GT(second.time, first.time);
  // The walk turns the hips a few degrees in that time; the keyed edit adds 20.
  EXPECT_GT(first.pose.rotations[0].angularDistance(second.pose.rotations[0]), 12.0 * kDegreesToRadians);
  EXPECT_EQ(testing::run_marionette({"bake", project.string(), "--out", (dir_ / "baked.bvh").string()}).code, 0);
  EXPECT_TRUE(app_running());
}

TEST_F(App, DroppingAFileOpensIt) {
  start({"builtin:"});
  pause_and_hide_panels();
  const Image builtin = still("3", "- GPU LBS");
  ASSERT_EQ(drop(testing::test_data("bvh_valid/multi_root.bvh")), 0) << app_err();
  wait_for_title("multi_root.bvh");
  EXPECT_GT(changed_fraction(builtin, settled()), 0.02);
  EXPECT_NE(app_err().find("opened"), std::string::npos) << app_err();
}

TEST_F(App, ABrokenFileShowsItsErrorAndTheAppGoesOn) {
  start({"builtin:"});
  keys({"space"});
  wait_for_title("- skeleton");
  const fs::path broken = testing::test_data("bvh_malformed/channels_count_7.bvh");
  std::this_thread::sleep_for(500ms);
  const Image before = screenshot();
  ASSERT_EQ(drop(broken), 0) << app_err();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (app_err().find("expected a channel count") == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(100ms);
  EXPECT_NE(app_err().find("channels_count_7.bvh:5:11: expected a channel count from 0 to 6"), std::string::npos)
      << app_err();
  std::this_thread::sleep_for(500ms);
  // The message appears in the File panel.
  EXPECT_GT(changed_fraction(testing::crop(before, 0, 0, 320, 200), testing::crop(screenshot(), 0, 0, 320, 200)),
            0.005);
  EXPECT_TRUE(app_running());
  keys({"2"});
  wait_for_title("builtin: - CPU LBS");  // the built-in character is still open, and the app answers
}

TEST_F(App, ThePathFieldOpensAFile) {
  start({"builtin:"});
  wait_for_title("builtin:");
  const fs::path file = fs::absolute(testing::test_data("bvh_valid/names_and_braces.bvh"));
  xdotool({"mousemove", "120", "60"});  // the File panel's path field
  xdotool({"click", "1"});
  // The field takes the keyboard from the next frame on; then select its text and type over it.
  std::this_thread::sleep_for(500ms);
  hold("ctrl+a");
  xdotool({"type", "--delay", "20", file.string()});
  hold("Return");
  wait_for_title("names_and_braces.bvh");
  EXPECT_TRUE(app_running());
}

// `view FILE --clip-file CLIP` plays CLIP on FILE through the humanoid maps, live; a clip of a skeleton that is
// no humanoid says why in the panel and the character's own clip plays on.
TEST_F(App, AClipFileOfAnotherSkeletonPlaysOnTheCharacterRetargeted) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  for (const auto& [clip, playing] : {std::pair{"bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh", true},
                                      std::pair{"skinned/gltf/Fox/Fox.glb", false}}) {
    SCOPED_TRACE(clip);
    start({"builtin:", "--clip-file", testing::shared_data(clip).string(), "--quit-after", "600"});
    keys({"ctrl+q"});
    const int status = wait_for_exit();
    window_.clear();
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << app_err();
    const nlohmann::json j = nlohmann::json::parse(read_file(dir_ / "app.out"));
    ASSERT_TRUE(j.contains("retarget")) << j.dump();
    EXPECT_EQ(j["retarget"]["playing"].get<bool>(), playing) << j.dump();
    if (playing) {
      EXPECT_TRUE(j["retarget"]["error"].get<std::string>().empty()) << j.dump();
      EXPECT_NE(app_err().find("retargeting"), std::string::npos) << app_err();
    } else {
      EXPECT_NE(j["retarget"]["error"].get<std::string>().find("expected a humanoid skeleton, found no"),
                std::string::npos)
          << j.dump();
    }
  }
}

// Play mode as a player meets it: a small database of Bandai clips (built here), key 6, W held for two seconds
// walks the character away from the camera; Ctrl+Q then ends the run and its JSON says how far the root went.
TEST_F(App, PlayModeWalksTheCharacterWhileWIsHeld) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const fs::path db = dir_ / "walks.mmdb";
  const testing::Result built = testing::run_marionette(
      {"match", "build", testing::shared_data("bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh").string(),
       testing::shared_data("bvh/bandai-locomotion/dataset-2_walk_normal_002.bvh").string(),
       testing::shared_data("bvh/bandai-standing/dataset-1_bow_normal_001.bvh").string(), "--out", db.string()});
  ASSERT_EQ(built.code, 0) << built.err;
  start({"builtin:", "--match", db.string(), "--quit-after", "600"});
  keys({"6"});
  wait_for_title("- play");
  xdotool({"keydown", "w"});
  std::this_thread::sleep_for(2500ms);
  xdotool({"keyup", "w"});
  std::this_thread::sleep_for(300ms);
  keys({"ctrl+q"});
  const int status = wait_for_exit();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << app_err();
  const nlohmann::json j = nlohmann::json::parse(read_file(dir_ / "app.out"));
  ASSERT_TRUE(j.contains("play")) << j.dump();
  const nlohmann::json& play = j["play"];
  EXPECT_TRUE(play["active"].get<bool>());
  EXPECT_EQ(play["character"], "file open");  // the built-in character, retargeted
  // Walking for two seconds (a second and more after the start): more than a leg's length.
  EXPECT_GT(play["travelled"].get<double>(), play["leg_length"].get<double>()) << play.dump();
  EXPECT_GT(play["searches"].get<int>(), 0);
  std::printf("play mode: %s\n", play.dump().c_str());
}

TEST_F(App, ReportsItsFrameRate) {
  const testing::Result r = testing::run(
      {testing::marionette_bin(), "view", "builtin:", "--view", "gpu-lbs", "--quit-after", "2", "--size", "960x640"},
      env());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["view"], "GPU LBS");
  EXPECT_GT(j["fps"].get<double>(), 1.0);
  std::printf("GPU LBS in a %dx%d window under Xvfb: %.1f fps (%s)\n", kWidth, kHeight, j["fps"].get<double>(),
              j["renderer"].get<std::string>().c_str());
}

TEST_F(App, RenderFallsBackToAHiddenWindowWhereThereIsADisplay) {
  const fs::path out = dir_ / "glfw.png";
  const testing::Result r = testing::run({testing::marionette_bin(), "render", "builtin:", "--context", "glfw",
                                          "--size", "200x150", "--out", out.string()},
                                         env());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"glfw: "), std::string::npos) << r.out;
  EXPECT_GT(testing::covered_fraction(testing::read_png(out)), 0.05);
}

TEST(AppWithoutDisplay, SaysSoInOneLineAndPointsAtRender) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{testing::marionette_bin()},
                                               std::vector<std::string>{testing::marionette_bin(), "view"}}) {
    std::vector<std::string> command = {"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY"};
    command.insert(command.end(), args.begin(), args.end());
    const testing::Result result = testing::run(command);
    EXPECT_EQ(result.code, 2);
    EXPECT_NE(result.err.find("marionette render"), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

}  // namespace
}  // namespace marionette
