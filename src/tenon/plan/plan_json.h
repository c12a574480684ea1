#pragma once

#include <string>

#include "tenon/plan/plan_document.h"

namespace tenon::plan {

// The plan file's JSON text (docs/plan-format.md), indented, ending in a newline.
std::string to_json(const PlanDocument& plan);

// Parses a plan file; throws InputError naming the file and the JSON path of the entry at fault.
PlanDocument read_plan_file(const std::string& path);
// The same for text already read; `name` stands for the file in messages.
PlanDocument parse_plan(const std::string& text, const std::string& name);

}  // namespace tenon::plan
