#include "marionette/pose_estimation/model_file.hpp"

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"
#include "marionette/nn/tflite_reader.hpp"

namespace marionette::pose {

nn::Model load_pose_model(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw InputError(
        fmt::format("{}: model file missing; run scripts/fetch_models.sh to fetch MediaPipe Pose's "
                    "models (or point MARIONETTE_MODELS at a folder that holds them)",
                    path.string()));
  return nn::load_tflite(path);
}

std::size_t find_output(const nn::Model& model, const std::string& name, const nn::Shape& shape) {
  for (std::size_t i = 0; i < model.outputs.size(); ++i) {
    const nn::Tensor& t = model.tensors[model.outputs[i]];
    if (t.name != name) continue;
    if (t.shape != shape)
      throw InputError(fmt::format("{}: output {} is {}, expected {}", model.name, name, nn::format_shape(t.shape),
                                   nn::format_shape(shape)));
    return i;
  }
  throw InputError(fmt::format("{}: no output named {} (is this MediaPipe Pose's model?)", model.name, name));
}

}  // namespace marionette::pose
