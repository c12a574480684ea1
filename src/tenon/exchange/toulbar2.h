#pragma once

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "tenon/exchange/cost_network.h"

namespace tenon::exchange {

// toulbar2's two text formats of a cost function network: wcsp (numbers only: a header, the
// domain sizes, then each function's scope, default cost and tuples) and cfn (JSON-like, with
// names). Both describe the same network, minimizing, with `top` as the forbidden cost.
enum class Format { kWcsp, kCfn };

// "wcsp" or "cfn"; empty when the text names neither.
std::optional<Format> format_named(std::string_view name);
std::string_view to_string(Format format);

void write_wcsp(std::ostream& out, const CostNetwork& network);
void write_cfn(std::ostream& out, const CostNetwork& network);
// Streams the network, so that a large one is never held as text in memory too.
void write_text(std::ostream& out, const CostNetwork& network, Format format);
std::string to_text(const CostNetwork& network, Format format);

// A solution as toulbar2 writes it (`-w=FILE`): one value index per network variable, in order,
// separated by white space. Throws InputError naming `file` and what is wrong when the text is
// not one index within its domain for each variable.
std::vector<std::size_t> read_solution(const std::string& text, const std::string& file,
                                       const std::vector<std::size_t>& domain_sizes);

}  // namespace tenon::exchange
