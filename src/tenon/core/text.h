#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tenon {

// Pieces of the messages errors carry, written one way everywhere.

// 'name', as messages quote the names of parts, operations, options and files.
std::string in_quotes(std::string_view text);
// A number at full precision (%.17g), so that a message shows exactly the value at fault.
std::string number_text(double value);
// A count too large to spell exactly, to three figures (%.3g): "3.82e+09".
std::string rough_text(double value);
// "a, b, c", or "(none)" for an empty list: the choices a message offers.
std::string join(const std::vector<std::string>& items);

}  // namespace tenon
