#include "app/capture_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/state.hpp"
#include "marionette/capture/landmark_fit.hpp"
#include "marionette/media/drawing.hpp"
#include "marionette/media/frame_source.hpp"
#include "marionette/pose_estimation/pose_estimator.hpp"

namespace marionette::app {
namespace {

constexpr const char* kModelNames[] = {"lite", "full", "heavy"};

// Nearest-pixel scaling to `width` wide: the window shows a small copy; the estimator reads the frames whole.
RgbImage scaled_to_width(const RgbImage& image, int width) {
  if (image.width <= width) return image;
  RgbImage out;
  out.width = width;
  out.height = std::max(1, image.height * width / image.width);
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      std::copy_n(image.at(x * image.width / out.width, y * image.height / out.height), 3, out.at(x, y));
  return out;
}

// The worker: every frame of the video through the estimator, in order, until the end or a cancel.
void estimate_all(CaptureWork& work, std::string path, PoseEstimatorOptions options, double image_fps) {
  try {
    PoseEstimator estimator = PoseEstimator::load(options);
    FrameSourceOptions source_options;
    source_options.image_fps = image_fps;
    const std::unique_ptr<FrameSource> source = open_frame_source(path, source_options);
    work.landmarks = estimate_frames(estimator, *source, image_fps, kMaxCaptureVideoFrames, [&](std::size_t) {
                       ++work.done;
                       return !work.cancel;
                     }).landmarks;
  } catch (const std::exception& e) {
    work.error = e.what();
  }
  work.finished = true;
}

// The fitted motion onto the timeline, through the character's humanoid map (the Retarget panel's).
void fit_onto_character(AppState& state, const LandmarkSequence& landmarks) {
  CapturePanel& p = state.capture;
  if (!state.character || !state.retarget.to) {
    p.error = "capture: open a humanoid character first";
    return;
  }
  const Character& c = state.character->character();
  LandmarkFitResult fit;
  try {
    const LandmarkFitRig rig =
        build_landmark_fit_rig(c.skeleton, c.layout(), state.retarget.to->map, state.retarget.to->reference.pose);
    LandmarkFitJob job{.rig = &rig, .landmarks = &landmarks, .options = {}, .output = &fit};
    job.options.filter = p.filter;
    job.options.lock_feet = p.lock_feet;
    if (!job.run()) {
      p.error = "capture: the landmarks could not be fitted";
      return;
    }
  } catch (const std::invalid_argument& e) {
    p.error = fmt::format("capture: {}", e.what());
    return;
  }
  const std::size_t found = fit.keys.keys.size();  // a key per frame fitted
  if (found == 0) {
    p.error = fmt::format("capture: no person found in {} frames", landmarks.frames.size());
    return;
  }
  state.timeline.clip = std::move(fit.keys);
  state.timeline.selected = -1;
  state.overrides.clear();
  state.playback.time = 0.0;
  p.message = fmt::format("{} of {} frames with a person, fitted onto {}; the keys are on the timeline", found,
                          landmarks.frames.size(), c.source);
}

}  // namespace

CaptureWork::~CaptureWork() {
  cancel = true;
  if (thread.joinable()) thread.join();
}

void open_capture_video(AppState& state, const std::string& path) {
  CapturePanel& p = state.capture;
  close_capture_video(state);
  p.path_field = path;
  try {
    FrameSourceOptions options;
    options.video.width = kCaptureThumbnailWidth;
    const std::unique_ptr<FrameSource> source = open_frame_source(path, options);
    CaptureVideo video;
    video.path = path;
    video.fps = source->info().fps > 0 ? source->info().fps : options.image_fps;
    VideoFrame frame;
    while (source->next(frame)) {
      if (static_cast<int>(video.frames.size()) == kMaxCaptureVideoFrames) {
        video.truncated = true;
        break;
      }
      video.frames.push_back(scaled_to_width(frame.image, kCaptureThumbnailWidth));
    }
    if (video.frames.empty()) throw std::runtime_error(fmt::format("{}: expected frames, found none", path));
    // A scaled video's frames are smaller than the input the landmarks are in.
    video.width = source->info().source_width;
    video.height = source->info().source_height;
    p.video = std::move(video);
    p.message = fmt::format("{} frames at {:.3g} frames/s{}", p.video->frames.size(), p.video->fps,
                            p.video->truncated ? fmt::format(" (the first {} only)", kMaxCaptureVideoFrames) : "");
  } catch (const std::exception& e) {
    p.error = e.what();
  }
}

void close_capture_video(AppState& state) {
  CapturePanel& p = state.capture;
  p.work.reset();
  p.video.reset();
  p.landmarks.reset();
  p.texture_frame = -1;
  p.error.clear();
  p.message.clear();
}

void start_capture(AppState& state) {
  CapturePanel& p = state.capture;
  if (!p.video || p.work) return;
  p.error.clear();
  p.landmarks.reset();
  p.texture_frame = -1;
  PoseEstimatorOptions options;
  options.model = static_cast<PoseModel>(std::clamp(p.model, 0, 2));
  p.work = std::make_unique<CaptureWork>();
  p.work->thread = std::thread(estimate_all, std::ref(*p.work), p.video->path, options, p.video->fps);
}

void poll_capture(AppState& state) {
  CapturePanel& p = state.capture;
  if (!p.work || !p.work->finished) return;
  if (p.work->thread.joinable()) p.work->thread.join();
  const std::unique_ptr<CaptureWork> work = std::move(p.work);
  if (!work->error.empty()) {
    p.error = work->error;
    return;
  }
  fit_onto_character(state, work->landmarks);
  p.landmarks = std::move(work->landmarks);
}

void wait_for_capture(AppState& state) {
  CapturePanel& p = state.capture;
  if (p.work && p.work->thread.joinable()) p.work->thread.join();
  poll_capture(state);
}

int capture_video_frame(const AppState& state) {
  const CapturePanel& p = state.capture;
  if (!p.video) return -1;
  const int last = static_cast<int>(p.video->frames.size()) - 1;
  return std::clamp(static_cast<int>(std::floor(state.playback.time * p.video->fps + 1e-6)), 0, last);
}

void capture_section(AppState& state) {
  CapturePanel& p = state.capture;
  ImGui::TextWrapped(
      "A video, an image or a folder of images of one person: Capture fits MediaPipe Pose's landmarks "
      "onto the character as timeline keys.");
  ImGui::SetNextItemWidth(-70.0f);
  const bool entered = ImGui::InputText("##capturepath", &p.path_field, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Open##capture") || entered) open_capture_video(state, p.path_field);
  if (!p.video) {
    if (!p.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", p.error.c_str());
    return;
  }
  ImGui::BeginDisabled(p.work != nullptr);
  ImGui::SetNextItemWidth(90.0f);
  ImGui::Combo("model", &p.model, kModelNames, 3);
  ImGui::SameLine();
  ImGui::Checkbox("filter", &p.filter);
  ImGui::SameLine();
  ImGui::Checkbox("lock feet", &p.lock_feet);
  if (ImGui::Button("Capture")) start_capture(state);
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (p.work) {
    const int total = static_cast<int>(std::min<std::size_t>(p.video->frames.size(), kMaxCaptureVideoFrames));
    const float fraction = total > 0 ? static_cast<float>(p.work->done) / static_cast<float>(total) : 0.0f;
    ImGui::ProgressBar(fraction, ImVec2(-70.0f, 0.0f), fmt::format("{}/{}", p.work->done.load(), total).c_str());
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) p.work->cancel = true;
  } else if (ImGui::Button("Close##capture")) {
    close_capture_video(state);
    return;
  }
  ImGui::Checkbox("landmarks on the video", &p.show_landmarks);
  if (!p.message.empty()) ImGui::TextWrapped("%s", p.message.c_str());
  if (!p.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", p.error.c_str());
}

void capture_video_window(AppState& state) {
  CapturePanel& p = state.capture;
  if (!p.video) return;
  const int index = capture_video_frame(state);
  const bool with_landmarks = p.show_landmarks && p.landmarks && index < static_cast<int>(p.landmarks->frames.size());
  const int key = with_landmarks ? index : -2 - index;  // a frame drawn with landmarks differs from one without
  const RgbImage& thumbnail = p.video->frames[static_cast<std::size_t>(index)];
  if (p.texture_frame != key || p.texture.get() == 0) {
    RgbImage shown = thumbnail;
    if (with_landmarks && p.landmarks->frames[static_cast<std::size_t>(index)]) {
      LandmarkFrame scaled = *p.landmarks->frames[static_cast<std::size_t>(index)];
      const float s = static_cast<float>(shown.width) / static_cast<float>(std::max(p.video->width, 1));
      for (ImageLandmark& l : scaled.image) {
        l.x *= s;
        l.y *= s;
      }
      LandmarkStyle style;
      style.thickness = 1.5f;
      style.radius = 2.0f;
      draw_landmarks(shown, scaled, style);
    }
    if (p.texture.get() == 0) p.texture = gl::make_texture();
    glBindTexture(GL_TEXTURE_2D, p.texture.get());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, shown.width, shown.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 shown.pixels.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    p.texture_frame = key;
  }
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(state.scene.x + 8), static_cast<float>(state.scene.y + 8)),
                          ImGuiCond_FirstUseEver);
  ImGui::Begin("Video", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(p.texture.get())),
               ImVec2(static_cast<float>(thumbnail.width), static_cast<float>(thumbnail.height)));
  ImGui::Text("frame %d of %zu", index, p.video->frames.size());
  ImGui::End();
}

}  // namespace marionette::app
