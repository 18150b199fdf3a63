// Text that came from outside (a file, an argument) made safe to print in a message: valid UTF-8
// is kept, invalid bytes and control characters are written as \xNN escapes, so a message never
// sends raw bytes of a hostile file to a terminal.
#pragma once

#include <string>
#include <string_view>

namespace hs {

std::string printableText(std::string_view text);

} // namespace hs
