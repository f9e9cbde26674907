// read_tflite on arbitrary bytes. InputError is the expected way to fail; anything else (a crash, another
// exception, a sanitizer report) is a bug. What reads is run by the reference code when it is small, which
// holds check_model to its promise: no operation of a checked model reads or writes out of bounds.
// Seeds: fuzz/seeds/tflite/*.tflite, made from the JSON beside them by
//   flatc -b --raw-binary src/marionette/nn/tflite.fbs fuzz/seeds/tflite/NAME.json (then NAME.bin -> NAME.tflite)
#include <cstdint>
#include <span>

#include "marionette/io/input_error.hpp"
#include "marionette/nn/reference.hpp"
#include "marionette/nn/tflite_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  try {
    const nn::Model model = nn::read_tflite(std::span(data, size), "fuzz.tflite");
    // Small models only: a valid shape may ask for up to 2^28 elements, too slow and too large to run here.
    std::int64_t elements = 0;
    for (const nn::Tensor& t : model.tensors) elements += nn::element_count(t.shape);
    if (elements > (1 << 16)) return 0;
    nn::ReferenceInterpreter interpreter(model);
    interpreter.run();
  } catch (const InputError&) {
  }
  return 0;
}
