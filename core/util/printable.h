#pragma once
// Text from clients made safe to print in a log line or on a terminal: printable ASCII and
// well-formed UTF-8 characters pass through, a backslash doubles, every other byte (newlines,
// escape sequences, C1 controls, broken UTF-8) is written \xNN, and text beyond `max_bytes`
// input bytes is cut with a note of the full length.
#include <cstddef>
#include <string>
#include <string_view>

namespace affordance::core {

// `escape_backslash` false keeps backslashes as they are, for text that is printable already
// in parts (a message quoting an escaped label) and must not be escaped twice.
std::string Printable(std::string_view text, std::size_t max_bytes = 256,
                      bool escape_backslash = true);

// True when `text` has no control character (below 0x20, or 0x7f): what the daemon stores.
bool HasNoControlCharacters(std::string_view text);

}  // namespace affordance::core
