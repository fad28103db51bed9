// CRC-32 (IEEE 802.3, the one of zlib and PNG) over a byte string.
#pragma once

#include <cstdint>
#include <string_view>

namespace svc::nn {

std::uint32_t crc32(std::string_view bytes);

}  // namespace svc::nn
