#include "marionette/pose_estimation/pose_estimator.hpp"

#include <chrono>
#include <cstdlib>

#include "marionette/media/frame_source.hpp"

#include "marionette/pose_estimation/pose_detector.hpp"
#include "marionette/pose_estimation/pose_landmarker.hpp"

namespace marionette {

std::string_view pose_model_name(PoseModel model) {
  switch (model) {
    case PoseModel::lite: return "lite";
    case PoseModel::full: return "full";
    case PoseModel::heavy: return "heavy";
  }
  return "full";
}

std::optional<PoseModel> parse_pose_model(std::string_view name) {
  for (PoseModel m : {PoseModel::lite, PoseModel::full, PoseModel::heavy})
    if (pose_model_name(m) == name) return m;
  return std::nullopt;
}

std::filesystem::path default_pose_models_dir() {
  constexpr const char* kPackage = "mediapipe-pose-0.5.1675469404";
  if (const char* models = std::getenv("MARIONETTE_MODELS"); models && *models)
    return std::filesystem::path(models) / kPackage;
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home ? home : ".") / ".cache" / "marionette" / "models" / kPackage;
}

struct PoseEstimator::Impl {
  PoseEstimatorOptions options;
  pose::PoseDetector detector;
  pose::PoseLandmarker landmarker;
  std::optional<pose::Roi> tracked;  // the crop the previous frame's landmarks give

  explicit Impl(const PoseEstimatorOptions& o)
      : options(o),
        detector(o.models_dir / "pose_detection.tflite", threads(o)),
        landmarker(o.models_dir / ("pose_landmark_" + std::string(pose_model_name(o.model)) + ".tflite"), threads(o)) {}

  static int threads(const PoseEstimatorOptions& o) {
    return o.threads > 0 ? o.threads : o.model == PoseModel::heavy ? 2 : 1;
  }
};

PoseEstimator PoseEstimator::load(const PoseEstimatorOptions& options) {
  return PoseEstimator(std::make_unique<Impl>(options));
}
PoseEstimator::PoseEstimator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseEstimator::~PoseEstimator() = default;
PoseEstimator::PoseEstimator(PoseEstimator&&) noexcept = default;
PoseEstimator& PoseEstimator::operator=(PoseEstimator&&) noexcept = default;

const PoseEstimatorOptions& PoseEstimator::options() const { return impl_->options; }

void PoseEstimator::reset() { impl_->tracked.reset(); }

std::optional<LandmarkFrame> PoseEstimator::estimate(const RgbImage& image, double time) {
  Impl& m = *impl_;
  if (image.width <= 0 || image.height <= 0) return std::nullopt;
  if (!m.tracked) {
    const std::vector<pose::Detection> people = m.detector.detect(image, m.options.min_detection_score);
    if (people.empty()) return std::nullopt;
    m.tracked = pose::PoseDetector::roi(people.front());
  }
  const pose::LandmarkResult result = m.landmarker.run(image, *m.tracked);
  if (!(result.presence >= m.options.min_presence_score)) {
    m.tracked.reset();
    return std::nullopt;
  }
  m.tracked = pose::PoseLandmarker::tracking_roi(result);
  LandmarkFrame frame;
  frame.time = time;
  frame.score = result.presence;
  std::array<Eigen::Vector3f, kBodyLandmarkCount> world;
  for (int i = 0; i < kBodyLandmarkCount; ++i) {
    const pose::RawLandmark& l = result.image[i];
    frame.image[i] = {l.position.x(), l.position.y(), l.position.z(), l.visibility};
    world[i] = result.world[i];
  }
  frame.world = world;
  return frame;
}

LandmarkPass estimate_frames(PoseEstimator& estimator, FrameSource& source, double fps, std::size_t max_frames,
                             const std::function<bool(std::size_t)>& progress) {
  using Clock = std::chrono::steady_clock;
  const auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  estimator.reset();
  LandmarkPass pass;
  const FrameSourceInfo& info = source.info();
  pass.landmarks.width = info.width;
  pass.landmarks.height = info.height;
  pass.landmarks.fps = info.fps > 0 ? info.fps : fps;
  pass.landmarks.model = std::string(pose_model_name(estimator.options().model));
  VideoFrame frame;
  while (pass.landmarks.frames.size() < max_frames) {
    auto start = Clock::now();
    if (!source.next(frame)) break;
    pass.decode_ms.push_back(ms_since(start));
    start = Clock::now();
    pass.landmarks.frames.push_back(estimator.estimate(frame.image, frame.time));
    pass.estimate_ms.push_back(ms_since(start));
    if (progress && !progress(pass.landmarks.frames.size())) break;
  }
  return pass;
}

}  // namespace marionette
