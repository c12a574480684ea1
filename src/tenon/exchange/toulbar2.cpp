#include "tenon/exchange/toulbar2.h"

#include <charconv>
#include <sstream>

#include "tenon/core/error.h"

namespace tenon::exchange {
namespace {

// Names in both formats must not hold spaces or the cfn's delimiters.
std::string plain_name(const std::string& name) {
  std::string result;
  for (char c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    result += plain ? c : '_';
  }
  if (result.empty() || (result[0] >= '0' && result[0] <= '9')) result = "p" + result;
  return result;
}

void write_wcsp_function(std::ostream& out, const CostFunction& function) {
  out << function.scope.size();
  for (const std::size_t variable : function.scope) out << ' ' << variable;
  out << ' ' << function.default_cost << ' ' << function.tuple_count() << '\n';
  for (std::size_t k = 0; k < function.tuple_count(); ++k) {
    for (const std::uint32_t value : function.tuple(k)) out << value << ' ';
    out << function.costs[k] << '\n';
  }
}

void write_cfn_function(std::ostream& out, const CostNetwork& network, std::size_t index) {
  const CostFunction& function = network.functions[index];
  out << "  f" << index << ": {scope: [";
  for (std::size_t i = 0; i < function.scope.size(); ++i) {
    out << (i ? " " : "") << network.variables[function.scope[i]].name;
  }
  out << "], defaultcost: " << function.default_cost << ", costs: [";
  for (std::size_t k = 0; k < function.tuple_count(); ++k) {
    out << (k ? "\n    " : "");
    for (const std::uint32_t value : function.tuple(k)) out << value << ' ';
    out << function.costs[k];
  }
  out << "]}" << (index + 1 < network.functions.size() ? "," : "") << '\n';
}

}  // namespace

std::optional<Format> format_named(std::string_view name) {
  if (name == "wcsp") return Format::kWcsp;
  if (name == "cfn") return Format::kCfn;
  return std::nullopt;
}

std::string_view to_string(Format format) {
  return format == Format::kWcsp ? "wcsp" : "cfn";
}

void write_wcsp(std::ostream& out, const CostNetwork& network) {
  out << plain_name(network.name) << ' ' << network.variables.size() << ' '
      << network.max_domain_size() << ' ' << network.functions.size() << ' ' << network.top << '\n';
  for (std::size_t i = 0; i < network.variables.size(); ++i) {
    out << (i ? " " : "") << network.variables[i].domain_size;
  }
  out << '\n';
  for (const auto& function : network.functions) write_wcsp_function(out, function);
}

void write_cfn(std::ostream& out, const CostNetwork& network) {
  out << "{problem: {name: " << plain_name(network.name) << ", mustbe: \"<" << network.top
      << "\"},\n variables: {";
  for (std::size_t i = 0; i < network.variables.size(); ++i) {
    out << (i ? ", " : "") << network.variables[i].name << ": " << network.variables[i].domain_size;
  }
  out << "},\n functions: {\n";
  for (std::size_t f = 0; f < network.functions.size(); ++f) write_cfn_function(out, network, f);
  out << "}}\n";
}

void write_text(std::ostream& out, const CostNetwork& network, Format format) {
  if (format == Format::kWcsp) {
    write_wcsp(out, network);
  } else {
    write_cfn(out, network);
  }
}

std::string to_text(const CostNetwork& network, Format format) {
  std::ostringstream out;
  write_text(out, network, format);
  return out.str();
}

std::vector<std::size_t> read_solution(const std::string& text, const std::string& file,
                                       const std::vector<std::size_t>& domain_sizes) {
  std::istringstream in(text);
  std::vector<std::size_t> values;
  std::string word;
  while (in >> word) {
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size()) {
      throw InputError({file, 0, 0}, "value " + std::to_string(values.size()) +
                                         " of the solution, '" + word +
                                         "', is not a value index; give the file toulbar2 "
                                         "wrote with -w");
    }
    if (values.size() < domain_sizes.size() && value >= domain_sizes[values.size()]) {
      throw InputError({file, 0, 0}, "value index " + word + " of variable " +
                                         std::to_string(values.size()) + " is past its domain of " +
                                         std::to_string(domain_sizes[values.size()]) +
                                         " values; is the map the one exported with this problem?");
    }
    values.push_back(value);
  }
  if (values.size() != domain_sizes.size()) {
    throw InputError({file, 0, 0},
                     "the solution gives " + std::to_string(values.size()) + " values for " +
                         std::to_string(domain_sizes.size()) +
                         " variables; an empty file means toulbar2 found no solution");
  }
  return values;
}

}  // namespace tenon::exchange
