// Text that came from outside (a file, an argument) made safe to print in a message: valid UTF-8
// is kept, invalid bytes and control characters (C0 including tab and newline, DEL, and the C1
// controls U+0080..U+009F) are written as \xNN escapes, so a message never sends raw bytes of a
// hostile file to a terminal. Every message and listing that quotes file content goes through
// one of these two.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hs {

// The whole text, escaped.
std::string printableText(std::string_view text);

// How many bytes of escaped text a message quotes of one field, key or value.
inline constexpr std::size_t kExcerptBytes = 40;

// The start of the text, escaped, at most maxBytes bytes of output (an escape or a UTF-8 character
// is never cut), followed by "…" (U+2026) when the text was longer: what a message quotes of a
// field that may be megabytes long.
std::string excerptText(std::string_view text, std::size_t maxBytes = kExcerptBytes);

} // namespace hs
