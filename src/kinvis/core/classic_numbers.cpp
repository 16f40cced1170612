#include "kinvis/core/classic_numbers.hpp"

#include <langinfo.h>
#include <locale.h>

#include <clocale>
#include <cstring>

namespace kinvis {

ClassicNumbers::ClassicNumbers() {
  if (const char* name = std::setlocale(LC_ALL, nullptr)) process_ = name;
  previous_ = uselocale(nullptr);
  // The common case (the command line, a Python that never set a locale) costs no allocation.
  if (std::strcmp(nl_langinfo(RADIXCHAR), ".") == 0 && nl_langinfo(THOUSEP)[0] == '\0') return;
  // newlocale consumes its base, so it is given a copy of the thread's locale; should the C
  // library refuse (out of memory), the thread keeps its locale.
  const locale_t copy = duplocale(previous_);
  if (copy == nullptr) return;
  own_ = newlocale(LC_NUMERIC_MASK, "C", copy);
  if (own_ == nullptr) {
    freelocale(copy);
    return;
  }
  uselocale(own_);
}

ClassicNumbers::~ClassicNumbers() {
  if (const char* now = std::setlocale(LC_ALL, nullptr); !process_.empty() && (now == nullptr || process_ != now))
    std::setlocale(LC_ALL, process_.c_str());
  if (own_ == nullptr) return;
  uselocale(previous_);
  freelocale(own_);
}

}  // namespace kinvis
