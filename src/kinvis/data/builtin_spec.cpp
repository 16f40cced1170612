#include "kinvis/data/builtin_spec.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {
constexpr const char* kPrefix = "builtin:";

std::string joinKeys(const std::vector<std::string>& keys) {
  if (keys.empty()) return "(none)";
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

std::string rangeText(double lo, double hi) {
  auto num = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  if (lo <= -1e300 && hi >= 1e300) return "a number";
  if (lo <= -1e300) return "a number <= " + num(hi);
  if (hi >= 1e300) return "a number >= " + num(lo);
  return "a number in [" + num(lo) + ", " + num(hi) + "]";
}
}  // namespace

bool isBuiltinSpec(const std::string& spec) { return spec.rfind(kPrefix, 0) == 0; }

BuiltinSpec parseBuiltinSpec(const std::string& spec) {
  if (!isBuiltinSpec(spec))
    throw InputError(spec, "", "expected builtin:NAME[?key=value&...]");
  BuiltinSpec out;
  out.text = spec;
  const std::string rest = spec.substr(std::string(kPrefix).size());
  const size_t q = rest.find('?');
  out.name = rest.substr(0, q);
  if (out.name.empty())
    throw InputError(spec, "", "missing dataset name; expected builtin:NAME[?key=value&...]");
  if (q == std::string::npos) return out;
  const std::string query = rest.substr(q + 1);
  size_t pos = 0;
  while (pos <= query.size()) {
    size_t amp = query.find('&', pos);
    if (amp == std::string::npos) amp = query.size();
    const std::string pair = query.substr(pos, amp - pos);
    pos = amp + 1;
    if (pair.empty()) {
      if (amp == query.size()) break;  // tolerate a trailing '&' or a bare '?'
      continue;
    }
    const size_t eq = pair.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(spec, "parameter '" + pair + "'", "expected key=value");
    const std::string key = pair.substr(0, eq);
    if (!out.params.emplace(key, pair.substr(eq + 1)).second)
      throw InputError(spec, "parameter '" + key + "'", "key given twice; expected each key once");
  }
  return out;
}

const std::string* BuiltinSpec::find(const std::string& key) const {
  read_.insert(key);
  auto it = params.find(key);
  return it == params.end() ? nullptr : &it->second;
}

bool BuiltinSpec::has(const std::string& key) const { return params.count(key) > 0; }

double BuiltinSpec::getDouble(const std::string& key, double fallback, double lo,
                              double hi) const {
  const std::string* v = find(key);
  if (!v) return fallback;
  const char* begin = v->c_str();
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(begin, &end);
  if (v->empty() || end != begin + v->size() || errno == ERANGE || !std::isfinite(d) || d < lo ||
      d > hi)
    throw InputError(text, "parameter " + key, "value '" + *v + "' is not " + rangeText(lo, hi));
  return d;
}

int64_t BuiltinSpec::getInt(const std::string& key, int64_t fallback, int64_t lo,
                            int64_t hi) const {
  const std::string* v = find(key);
  if (!v) return fallback;
  int64_t x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (v->empty() || ec != std::errc() || p != v->data() + v->size() || x < lo || x > hi) {
    std::string expected = "an integer";
    if (lo != INT64_MIN && hi != INT64_MAX)
      expected += " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    else if (lo != INT64_MIN)
      expected += " >= " + std::to_string(lo);
    else if (hi != INT64_MAX)
      expected += " <= " + std::to_string(hi);
    throw InputError(text, "parameter " + key, "value '" + *v + "' is not " + expected);
  }
  return x;
}

uint64_t BuiltinSpec::getUint(const std::string& key, uint64_t fallback) const {
  const std::string* v = find(key);
  if (!v) return fallback;
  uint64_t x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (v->empty() || ec != std::errc() || p != v->data() + v->size())
    throw InputError(text, "parameter " + key,
                     "value '" + *v + "' is not a non-negative integer");
  return x;
}

bool BuiltinSpec::getBool(const std::string& key, bool fallback) const {
  const std::string* v = find(key);
  if (!v) return fallback;
  if (*v == "1" || *v == "true" || *v == "on" || *v == "yes") return true;
  if (*v == "0" || *v == "false" || *v == "off" || *v == "no") return false;
  throw InputError(text, "parameter " + key,
                   "value '" + *v + "' is not a boolean; expected 1/0, true/false, on/off");
}

std::string BuiltinSpec::getString(const std::string& key, const std::string& fallback) const {
  const std::string* v = find(key);
  return v ? *v : fallback;
}

void BuiltinSpec::rejectUnused(const std::vector<std::string>& known) const {
  for (const auto& [key, value] : params) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok)
      throw InputError(text, "parameter " + key,
                       "unknown key for builtin:" + name + "; accepted keys: " + joinKeys(known));
  }
}

void BuiltinSpec::rejectUnread() const {
  rejectUnused(std::vector<std::string>(read_.begin(), read_.end()));
}

}  // namespace kinvis
