// Damaging shards on purpose, as a bad disk block would: for the tests of checksums and of
// --on-bad-shard.
#pragma once

#include <cstdint>
#include <string>

namespace itraj::test {

/// Flips bit 4 of byte `byte` of the first stored chunk of `dataset` (e.g. "agents/length_m")
/// in the HDF5 file at `path`, in place. Returns the chunk's size on disk in bytes (its stored
/// values, then the 4-byte Fletcher-32 checksum). Fails the calling test (gtest) when the
/// dataset or its chunk cannot be found or `byte` is not inside the chunk's values.
uint64_t damage_first_chunk(const std::string& path, const std::string& dataset, uint64_t byte = 6);

}  // namespace itraj::test
