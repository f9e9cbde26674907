#pragma once
// Loading the pose models, and finding their outputs by name.
#include <filesystem>
#include <string>

#include "marionette/nn/model.hpp"

namespace marionette::pose {

// The model at `path`; a missing file is an InputError that says how to get it (scripts/fetch_models.sh).
nn::Model load_pose_model(const std::filesystem::path& path);

// The position in model.outputs of the output tensor named `name` with `shape`; InputError otherwise.
std::size_t find_output(const nn::Model& model, const std::string& name, const nn::Shape& shape);

}  // namespace marionette::pose
