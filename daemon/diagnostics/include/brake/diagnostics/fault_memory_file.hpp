#pragma once
// The fault memory's file format, version 1, little-endian: a header (magic
// "BGFM", version, record size, operation cycle, sequence, record count), a
// record per DTC (code, status, counts, occurrences, snapshot), and a CRC-32
// of everything before it. A record whose code this version does not know is
// skipped; one it does not find stays never failed. A file that is short, torn, corrupt or
// from a newer version is refused with the reason, never half-read. Pure.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "brake/diagnostics/fault_memory.hpp"

namespace brake::diagnostics {

inline constexpr std::uint16_t kFaultFileVersion = 1;
inline constexpr std::size_t kFaultHeaderBytes = 22;
inline constexpr std::size_t kFaultRecordBytes = 4 + 1 + 4 + 2 + 4 * 8 + (4 * 8 + 2 + proto::kMaxBogies * 2 * 8);
inline constexpr std::size_t kFaultFileMaxBytes = kFaultHeaderBytes + proto::kDtcCount * kFaultRecordBytes + 4;

using FaultFileBuffer = std::array<std::uint8_t, kFaultFileMaxBytes>;

// Writes the image into `out`; returns the file's length.
std::size_t encode_fault_file(const FaultImage& image, FaultFileBuffer& out) noexcept;

struct FaultFileRead {
  FaultImage image;
  std::string error;      // empty: the image is the file's
  std::size_t skipped = 0;  // records with a code this gateway does not know
};
FaultFileRead decode_fault_file(std::span<const std::uint8_t> bytes);

}  // namespace brake::diagnostics
