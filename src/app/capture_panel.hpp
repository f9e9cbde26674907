#pragma once
// Markerless capture in the app: a video (or an image, or a folder of images) opened beside the character and
// played in step with the playhead; Capture runs MediaPipe Pose over every frame on a worker thread (the
// panel shows its progress and the window stays live), then fits the landmarks onto the loaded character
// (capture/landmark_fit, through the Retarget panel's humanoid map of the character). The fitted motion
// becomes the timeline's keys: it plays, edits, saves and bakes like any keys, and the landmarks are drawn on
// the video.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "marionette/capture/landmarks.hpp"
#include "marionette/media/image.hpp"
#include "marionette/render/gl.hpp"

namespace marionette::app {

struct AppState;

// Frames kept for showing (each at most kCaptureThumbnailWidth pixels wide): a minute at 30 frames a second.
inline constexpr int kMaxCaptureVideoFrames = 1800;
inline constexpr int kCaptureThumbnailWidth = 320;

struct CaptureVideo {
  std::string path;
  int width = 0, height = 0;  // the input's own size, which landmarks are in
  double fps = 30.0;
  std::vector<RgbImage> frames;  // scaled down for the window
  bool truncated = false;        // longer than kMaxCaptureVideoFrames: only that many are shown and captured
};

// The worker's side: it writes progress and, once `finished`, the landmarks or the error.
struct CaptureWork {
  std::atomic<int> done{0};
  std::atomic<bool> cancel{false}, finished{false};
  LandmarkSequence landmarks;
  std::string error;
  std::thread thread;
  ~CaptureWork();
};

struct CapturePanel {
  std::string path_field;  // the video to open
  int model = 1;           // lite, full, heavy
  bool filter = true, lock_feet = true, show_landmarks = true;
  std::optional<CaptureVideo> video;
  std::unique_ptr<CaptureWork> work;          // while a capture runs
  std::optional<LandmarkSequence> landmarks;  // the last capture's, drawn on the video
  gl::Texture texture;                        // the frame shown, with its landmarks
  int texture_frame = -1;
  std::string error, message;
};

// Opens `path` and reads its frames for showing; errors go to the panel.
void open_capture_video(AppState& state, const std::string& path);
void close_capture_video(AppState& state);
// Starts the estimator over the video on a worker thread (nothing when one runs or no video is open).
void start_capture(AppState& state);
// Each frame: when the worker has finished, its landmarks fitted onto the character and laid on the timeline.
void poll_capture(AppState& state);
// Blocks until the running capture ends, then polls (tests, and closing the app).
void wait_for_capture(AppState& state);
// The video's frame at the playhead.
int capture_video_frame(const AppState& state);

// ImGui: the panel section, and the window beside the scene that shows the video.
void capture_section(AppState& state);
void capture_video_window(AppState& state);

}  // namespace marionette::app
