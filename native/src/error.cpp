#include "error.h"

#include <cstdint>

namespace lightopt {

namespace {

// The length of the valid UTF-8 sequence at text[i], or 0 (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF).
size_t utf8Length(const std::string &text, size_t i) {
    const auto byte = [&](size_t k) { return uint8_t(text[k]); };
    const uint8_t lead = byte(i);
    if (lead < 0x80) return 1;
    size_t length = 0;
    uint8_t low = 0x80, high = 0xBF;  // the allowed range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF) length = 2;
    else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        if (lead == 0xE0) low = 0xA0;
        if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        if (lead == 0xF0) low = 0x90;
        if (lead == 0xF4) high = 0x8F;
    } else {
        return 0;
    }
    if (i + length > text.size() || byte(i + 1) < low || byte(i + 1) > high) return 0;
    for (size_t k = 2; k < length; ++k)
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
    return length;
}

std::string escaped(uint8_t byte) {
    static const char kHex[] = "0123456789abcdef";
    return {'\\', 'x', kHex[byte >> 4], kHex[byte & 15]};
}

// The longest prefix of at most bytes that ends between characters.
size_t characterBoundary(const std::string &text, size_t bytes) {
    while (bytes > 0 && bytes < text.size() && (uint8_t(text[bytes]) & 0xC0) == 0x80) --bytes;
    return bytes;
}

}  // namespace

std::string printableMessage(const std::string &text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();) {
        const size_t length = utf8Length(text, i);
        const uint8_t byte = uint8_t(text[i]);
        if (byte == '\n' || byte == '\r' || byte == '\t') out += ' ';
        else if (length == 0 || byte < 0x20 || byte == 0x7f) out += escaped(byte);
        else out.append(text, i, length);
        i += length ? length : 1;
    }
    if (out.size() <= kMaxMessageBytes) return out;
    const size_t head = characterBoundary(out, kMaxMessageBytes * 3 / 4);
    const size_t tail_start = characterBoundary(out, out.size() - kMaxMessageBytes / 8);
    return out.substr(0, head) + " [... " + std::to_string(tail_start - head) + " bytes left out ...] " +
           out.substr(tail_start);
}

}  // namespace lightopt
