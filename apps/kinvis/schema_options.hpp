#pragma once
// Command-line options made from the library's option schema (kinvis/api/option_schema.hpp): the
// spelling (--particle-size), the help line, the range or choices check and the help group all
// come from the one table; the command line only binds each option to its field.
#include <CLI/CLI.hpp>

#include <type_traits>

#include "kinvis/api/option_schema.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis::app {

/// Adds the schema option `name` to `command`, bound to `value`.
template <class T>
CLI::Option* addSchemaOption(CLI::App& command, const std::string& name, T& value) {
  const OptionSpec& spec = optionSpec(name);
  const std::string spelling = commandLineSpelling(name);
  CLI::Option* option = nullptr;
  if constexpr (std::is_same_v<T, bool>)
    option = command.add_flag(spelling, value, spec.doc);
  else
    option = command.add_option(spelling, value, spec.doc);
  const bool bounded = spec.min > -std::numeric_limits<double>::infinity() ||
                       spec.max < std::numeric_limits<double>::infinity();
  if ((spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer) && bounded) {
    option->check(CLI::Validator(
        [&spec](std::string& text) -> std::string {
          try {
            checkOptionValue(spec, std::stod(text));
          } catch (const ParameterError& e) {
            return e.detail();
          } catch (const std::exception&) {
            return "'" + text + "' is not a number";
          }
          return "";
        },
        "", "schema range"));
  }
  if (spec.kind == OptionKind::Choice)
    option->check(CLI::Validator(
        [&spec](std::string& text) -> std::string {
          try {
            checkOptionChoice(spec, text);
          } catch (const ParameterError& e) {
            return e.detail();
          }
          return "";
        },
        "", "schema choice"));
  if (spec.group != "Simulation" && spec.group != "Rendering") option->group(spec.group);
  return option;
}

}  // namespace kinvis::app
