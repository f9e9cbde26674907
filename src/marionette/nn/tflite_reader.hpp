#pragma once
// Reading TensorFlow Lite models (.tflite: a FlatBuffer, schema tflite.fbs) into a Model. A hostile file gets
// an InputError naming the file and what is wrong ("pose.tflite: tensor 12: buffer holds 100 bytes, shape
// [10, 10] needs 400"), never a crash: the FlatBuffers verifier first, then every index, type, shape and size
// (check_model). Operators outside the pose models' set are refused by name ("... uses operator MUL (18),
// which is not supported").
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "marionette/nn/model.hpp"

namespace marionette::nn {

// `name` prefixes every message (the file's path).
Model read_tflite(std::span<const std::uint8_t> bytes, const std::string& name);
// The file at `path` (InputError where it cannot be read).
Model load_tflite(const std::filesystem::path& path);

}  // namespace marionette::nn
