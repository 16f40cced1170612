#pragma once
// Numbers in text are read and written with a decimal point, whatever locale the host process
// has chosen. The command line never calls setlocale, but Python programs and ParaView often do
// (locale.setlocale(locale.LC_ALL, "") in a German session makes the radix a comma): then strtod
// reads the "0.5" of a header or an option as 0, and snprintf writes "0,5" into a manifest or a
// shader, in kinvis and in the libraries it reads files with (ITK, NrrdIO, GDCM).
#include <clocale>
#include <locale>
#include <sstream>
#include <string>

namespace kinvis {

/// While alive, the calling thread reads and writes numbers as the "C" locale does; every other
/// category of the thread's locale, and every other thread, is left as it was. Nests, and
/// restores the thread's previous locale on destruction. It also puts back the process's locale
/// should a library change it meanwhile: ITK's VTK reader sets std::locale::global, which sets
/// the whole process to "C" and so would leave a Python program's own numbers, dates and text
/// encoding changed behind its back. Each front end hosted in a process whose locale it does not
/// own holds one for every call into kinvis (python/src), and threads kinvis starts for such a
/// call hold their own.
class ClassicNumbers {
 public:
  ClassicNumbers();
  ~ClassicNumbers();
  ClassicNumbers(const ClassicNumbers&) = delete;
  ClassicNumbers& operator=(const ClassicNumbers&) = delete;

 private:
  locale_t previous_ = nullptr;  // the thread's locale before (LC_GLOBAL_LOCALE when it had none)
  locale_t own_ = nullptr;       // a copy of it with LC_NUMERIC "C"; null when it already was
  std::string process_;          // the process's locale before, as setlocale names it
};

/// A string stream that writes numbers as the "C" locale does ("0.5", "10000"), whatever C++
/// global locale the host process has set: every new stream takes std::locale::global's, which
/// ClassicNumbers does not change (it is the process's, not the thread's). For numbers that go
/// into files and messages.
class ClassicOStream : public std::ostringstream {
 public:
  ClassicOStream() { imbue(std::locale::classic()); }
};

/// A string stream that reads text as the "C" locale does, whatever C++ global locale is set.
class ClassicIStream : public std::istringstream {
 public:
  explicit ClassicIStream(const std::string& text) : std::istringstream(text) { imbue(std::locale::classic()); }
};

}  // namespace kinvis
