#pragma once
// A file's bytes quoted in a one-line error message, shared by the mesh and volume readers'
// checks. Internal to the io layer.
#include <string>
#include <string_view>

namespace kinvis::io {

/// At most `limit` characters of text ("..." after them when there were more), every byte that
/// is not printable ASCII shown as '?', so that a message stays one line of text whatever the
/// file holds.
inline std::string printable(std::string_view text, size_t limit = 40) {
  std::string shown(text.substr(0, limit));
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  if (text.size() > limit) shown += "...";
  return shown;
}

}  // namespace kinvis::io
