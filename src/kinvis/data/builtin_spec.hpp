#pragma once
// Builtin dataset specifications: "builtin:NAME?key=value&key=value" (DESIGN.md, the INPUT argument).
// Generic for meshes and volumes: typed getters record which keys were read, and rejectUnused /
// rejectUnread turn a typo such as "builtin:torus?RR=2" into an InputError naming the accepted keys.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace kinvis {

/// A parsed builtin spec. Every error it throws is an InputError whose source is `text`.
struct BuiltinSpec {
  std::string text;                          ///< the spec as given, for error messages
  std::string name;                          ///< NAME, e.g. "torus"
  std::map<std::string, std::string> params; ///< key -> raw value text

  /// True when key was given.
  bool has(const std::string& key) const;
  /// Value of key as a finite number in [lo, hi], or fallback when absent.
  double getDouble(const std::string& key, double fallback, double lo = -1e300,
                   double hi = 1e300) const;
  /// Value of key as an integer in [lo, hi], or fallback when absent.
  int64_t getInt(const std::string& key, int64_t fallback, int64_t lo = INT64_MIN,
                 int64_t hi = INT64_MAX) const;
  /// Value of key as an unsigned 64-bit integer (e.g. a seed), or fallback when absent.
  uint64_t getUint(const std::string& key, uint64_t fallback) const;
  /// Value of key as a boolean (1/0, true/false, on/off, yes/no), or fallback when absent.
  bool getBool(const std::string& key, bool fallback) const;
  /// Raw value text of key, or fallback when absent.
  std::string getString(const std::string& key, const std::string& fallback) const;

  /// Throws InputError naming the first given key that is not in known, and listing known.
  void rejectUnused(const std::vector<std::string>& known) const;
  /// Throws InputError naming the first given key that no getter has read (lists the read keys).
  void rejectUnread() const;

 private:
  const std::string* find(const std::string& key) const;
  mutable std::set<std::string> read_;  // keys looked up by a getter, given or not
};

/// True when spec starts with "builtin:".
bool isBuiltinSpec(const std::string& spec);

/// Parses "builtin:NAME?k=v&k=v"; throws InputError on an empty name, an empty or repeated key,
/// or a pair without '='. Values are kept as text; the getters check them.
BuiltinSpec parseBuiltinSpec(const std::string& spec);

}  // namespace kinvis
