// The fault part of a scenario's execution section (scenario.cpp; docs/closed_loop.md, "Faults").
#pragma once

#include "emma/kernel/execution.hpp"
#include "yaml_reader.hpp"

namespace emma {

// `faults: [{kind, at_s, ...}]`, and the older `sensor_fault` and `chassis_stall` keys as entries of it;
// the detection settings. Fails at the offending field.
void parse_faults(const yaml::Field& execution, ExecutionSettings& e);
// A list of `{kind, at_s, ...}` entries (the section's `faults:`, or a variant's).
std::vector<InjectedFault> parse_fault_list(const yaml::Field& list);

}  // namespace emma
