// A PNG image from RGB pixels (zlib's deflate and CRC), for maps too fine to draw cell by cell.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace selfright::compare {

/// The PNG file of a `width` x `height` image, rows top to bottom, 3 bytes (R, G, B) a pixel.
std::string EncodePng(std::size_t width, std::size_t height, const std::vector<std::uint8_t>& rgb);

/// `bytes` in base64 (RFC 4648), for a data: URI.
std::string Base64(const std::string& bytes);

}  // namespace selfright::compare
