#pragma once
// Motion-matching databases (motion_matching/motion_database.hpp) as .mmdb files, built once by
// `marionette match build` and read by every run.
//
// Layout: a 32-byte header, little-endian, then the payload:
//   bytes  0-7   magic "MRNTMMDB"
//   bytes  8-11  format version (u32), kMotionDatabaseVersion
//   bytes 12-15  flags (u32), 0
//   bytes 16-23  payload size in bytes (u64)
//   bytes 24-31  FNV-1a 64 checksum of the payload (u64)
//   bytes 32-    the payload: a FlatBuffers buffer of motion_database.fbs holding every field of the database
//                (the skeleton without its BVH channels)
// The checksum catches a damaged or truncated file before FlatBuffers reads it; the FlatBuffers verifier
// then bounds every offset, and every invariant of MotionDatabase is checked, so that what reads is a
// database the search and the controller can use as it is.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/motion_matching/motion_database.hpp"

namespace marionette {

inline constexpr std::size_t kMotionDatabaseHeaderSize = 32;
inline constexpr std::uint32_t kMotionDatabaseVersion = 1;
// FlatBuffers buffers are smaller than 2^31 - 1 bytes; so is the payload.
inline constexpr std::size_t kMaxMotionDatabasePayload = (std::size_t{1} << 31) - 2;

// The bytes of a .mmdb file. Throws std::invalid_argument for a database that breaks the invariants
// parse_motion_database checks or does not fit kMaxMotionDatabasePayload: only a bug builds such a database.
std::string format_motion_database(const MotionDatabase& db);

// Throws InputError, each message starting with `file`:
//   "FILE: expected a Marionette motion database (.mmdb), found a BVH file" (short or without the magic)
//   "FILE: expected motion database version 1, found version N (rebuild it with `marionette match build`)"
//   "FILE: expected N bytes of payload with checksum X, found M bytes with checksum Y (the file is damaged or
//    truncated)"
//   "FILE: expected a FlatBuffers payload of motion_database.fbs, found N bytes that do not verify"
//   "FILE: ranges[3].end: expected ..., found ..." (a field that breaks an invariant of MotionDatabase, or
//   storage shared between fields so that reading them would take more memory than the file holds)
MotionDatabase parse_motion_database(std::string_view bytes, std::string_view file);
// Regular files only (io/file.hpp's read_file), at most a full header and payload in size.
MotionDatabase read_motion_database(const std::filesystem::path& path);
// Atomic (write_file_atomically): OutputError on failure, leaving the old file or none.
void write_motion_database(const std::filesystem::path& path, const MotionDatabase& db);

// A .mmdb file of `payload`: the header above (version kMotionDatabaseVersion, flags 0, the payload's size
// and checksum), then the payload. format_motion_database ends with it; tests and the fuzzer wrap payloads
// they build with it.
std::string motion_database_file(std::string_view payload);

}  // namespace marionette
