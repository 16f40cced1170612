// The list of rules, in the order Sec. IV applies them (IV-B, IV-C, IV-D). Adding a rule is one
// file in rules/ plus one line here.
#include "kinvis/particles/rule.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

const std::vector<std::string>& ruleNames() {
  static const std::vector<std::string> names{"pcd", "flock", "prefer", "repel", "density"};
  return names;
}

std::unique_ptr<Rule> makeRule(const std::string& name) {
  if (name == "pcd") return std::make_unique<PcdRule>();
  if (name == "flock") return std::make_unique<FlockRule>();
  if (name == "prefer") return std::make_unique<PreferRule>();
  if (name == "repel") return std::make_unique<RepelRule>();
  if (name == "density") return std::make_unique<DensityRule>();
  return nullptr;
}

}  // namespace kinvis
