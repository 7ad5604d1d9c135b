#pragma once
#include <cstdint>
#include <span>

namespace brake::proto {

// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final xor 0xFF), as AUTOSAR
// Crc_CalculateCRC8 and E2E profile 1 use it. Check value for "123456789": 0x4B.
// `start` continues a running CRC: pass the previous result.
std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes, std::uint8_t start = 0x00) noexcept;

}  // namespace brake::proto
