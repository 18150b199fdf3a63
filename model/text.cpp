// Printable text for messages (see text.hpp).
#include "text.hpp"

#include <cstdio>

namespace hs {

namespace {

// Length of the valid UTF-8 sequence starting at text[i] (RFC 3629: no overlong forms, no
// surrogates, at most U+10FFFF), or 0 when the bytes there are not one.
std::size_t utf8Length(std::string_view text, std::size_t i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xbf; // allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf)
        n = 2;
    else if (c == 0xe0) {
        n = 3;
        lo = 0xa0;
    } else if ((c >= 0xe1 && c <= 0xec) || c == 0xee || c == 0xef)
        n = 3;
    else if (c == 0xed) {
        n = 3;
        hi = 0x9f;
    } else if (c == 0xf0) {
        n = 4;
        lo = 0x90;
    } else if (c >= 0xf1 && c <= 0xf3)
        n = 4;
    else if (c == 0xf4) {
        n = 4;
        hi = 0x8f;
    } else
        return 0;
    if (i + n > text.size())
        return 0;
    if (byte(i + 1) < lo || byte(i + 1) > hi)
        return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xbf)
            return 0;
    return n;
}

// The escaped form of the character at text[i], appended to out; returns the bytes it used.
std::size_t appendPrintable(std::string& out, std::string_view text, std::size_t i)
{
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
        out += static_cast<char>(c);
        return 1;
    }
    if (c >= 0x80) {
        // U+0080..U+009F (C2 80..C2 9F) are the C1 controls: escaped like C0.
        if (const std::size_t n = utf8Length(text, i);
            n > 0 && !(c == 0xc2 && static_cast<unsigned char>(text[i + 1]) <= 0x9f)) {
            out.append(text.substr(i, n));
            return n;
        }
    }
    char escaped[8];
    std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
    out += escaped;
    return 1;
}

} // namespace

std::string printableText(std::string_view text)
{
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();)
        i += appendPrintable(out, text, i);
    return out;
}

std::string excerptText(std::string_view text, std::size_t maxBytes)
{
    std::string out;
    std::string piece;
    std::size_t i = 0;
    while (i < text.size()) {
        piece.clear();
        const std::size_t used = appendPrintable(piece, text, i);
        if (out.size() + piece.size() > maxBytes)
            break;
        out += piece;
        i += used;
    }
    if (i < text.size())
        out += "\u2026";
    return out;
}

} // namespace hs
