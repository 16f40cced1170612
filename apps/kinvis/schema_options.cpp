#include "schema_options.hpp"

#include "kinvis/core/error.hpp"

namespace kinvis::app {

CLI::Option* addSchemaOption(CLI::App& command, const std::string& name, JobOptions& options) {
  const OptionSpec& spec = optionSpec(name);
  const std::string spelling = commandLineSpelling(parameterName(spec));
  CLI::Option* option = nullptr;
  if (spec.kind == OptionKind::Flag) {
    option = command.add_flag_function(
        spelling,
        [&options, &spec](int64_t count) {
          setOption(options, spec.name, count > 0 ? "true" : "false");
        },
        spec.doc);
  } else {
    option = command.add_option(
        spelling,
        [&options, &spec](const CLI::results_t& texts) {
          setOptionValues(options, spec.name,
                          spec.repeatable ? texts : CLI::results_t{texts.back()});
          return true;
        },
        spec.doc);
    const bool numeric = spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer;
    option->type_name(spec.kind == OptionKind::Integer ? "INT" : numeric ? "FLOAT" : "TEXT");
    if (spec.repeatable)
      option->expected(CLI::detail::expected_max_vector_size);  // as a std::vector binding
    if (spec.kind != OptionKind::Text)  // the library's check, so the message is the setter's
      option->check(
          CLI::Validator([&spec](std::string& text) { return optionValueProblem(spec, text); }, "",
                         numeric ? "schema range" : "schema choice"));
  }
  if (spec.group != "Simulation" && spec.group != "Rendering") option->group(spec.group);
  return option;
}

void addSchemaGroup(CLI::App& command, const std::string& group, JobOptions& options,
                    const std::vector<std::string>& skip) {
  addSchemaRows(command, optionRows({group}, skip), options);
}

void addSchemaRows(CLI::App& command, const std::vector<const OptionSpec*>& rows,
                   JobOptions& options) {
  for (const OptionSpec* spec : rows) addSchemaOption(command, spec->name, options);
}

}  // namespace kinvis::app
