// parse_motion_database on arbitrary bytes. InputError is the expected way to fail; anything else (a crash,
// another exception, a sanitizer report) is a bug. What parses must format to bytes that parse to the same
// database. Random bytes never match the header's checksum, so each input is also tried with the size and
// checksum recomputed for the bytes after the header: that reaches the FlatBuffers verifier and the checks of
// every invariant.
#include <cstdint>
#include <string>
#include <string_view>

#include "marionette/io/input_error.hpp"
#include "marionette/io/motion_database_file.hpp"

#include "fuzz_bug.hpp"

namespace {

void parse(std::string_view bytes) {
  using namespace marionette;
  try {
    const MotionDatabase db = parse_motion_database(bytes, "fuzz.mmdb");
    const std::string again = format_motion_database(db);
    if (format_motion_database(parse_motion_database(again, "again.mmdb")) != again)
      fuzz_bug("a database that does not read back as written");
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  parse(bytes);
  if (size < kMotionDatabaseHeaderSize) return 0;
  // The input's magic, version and flags; the size and checksum of its payload.
  std::string fixed = motion_database_file(bytes.substr(kMotionDatabaseHeaderSize));
  fixed.replace(0, 16, bytes.substr(0, 16));
  if (fixed != bytes) parse(fixed);
  return 0;
}
