#pragma once
// Command-line options made from the library's option schema (kinvis/api/option_schema.hpp): the
// spelling (--particle-size), the help line, the range or choices check and the help group all
// come from the one table, and each value given is set through kinvis::setOption
// (kinvis/api/job_options.hpp) into the command's JobOptions.
#include <CLI/CLI.hpp>

#include "kinvis/api/job_options.hpp"

namespace kinvis::app {

/// Adds the schema option `name` to `command`; its values go to `options` through setOption.
CLI::Option* addSchemaOption(CLI::App& command, const std::string& name, JobOptions& options);
/// Adds every schema option of the help group `group`, in the schema's order, except `skip`.
void addSchemaGroup(CLI::App& command, const std::string& group, JobOptions& options,
                    const std::vector<std::string>& skip = {});
/// Adds the schema options `rows` (bakeOptionRows(), playOptionRows()), in that order.
void addSchemaRows(CLI::App& command, const std::vector<const OptionSpec*>& rows,
                   JobOptions& options);

}  // namespace kinvis::app
