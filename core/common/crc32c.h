#ifndef MIRAGE_CORE_COMMON_CRC32C_H_
#define MIRAGE_CORE_COMMON_CRC32C_H_

#include <cstddef>
#include <cstdint>

namespace mirage::common {

// CRC-32C (Castagnoli) of 'size' bytes, continuing from 'crc' (0 for a fresh checksum).
// Uses the SSE4.2 instruction when the CPU has it, a table otherwise; both give one value.
uint32_t Crc32c(const void* data, size_t size, uint32_t crc = 0);

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_CRC32C_H_
