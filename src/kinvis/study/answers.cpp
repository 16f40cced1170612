#include "kinvis/study/answers.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "kinvis/core/error.hpp"

namespace kinvis {

const std::string& answersCsvHeader() {
  static const std::string header =
      "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out";
  return header;
}

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool isName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

}  // namespace

std::vector<StudyAnswer> parseAnswersCsv(const std::string& text, const std::string& source) {
  std::vector<StudyAnswer> out;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool headerSeen = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(lineNo);
    if (!headerSeen) {
      if (line != answersCsvHeader())
        throw InputError(
            source, where,
            "not a kinvis study results file; expected the header '" + answersCsvHeader() + "'");
      headerSeen = true;
      continue;
    }
    const std::vector<std::string> f = splitCsvLine(line);
    if (f.size() != 13)
      throw InputError(source, where,
                       "expected 13 comma-separated fields, found " + std::to_string(f.size()));
    auto integer = [&](const std::string& s, const char* column, long lo, long hi) {
      char* end = nullptr;
      const long v = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end != '\0' || v < lo || v > hi)
        throw InputError(source, where,
                         std::string(column) + " '" + s + "' is not an integer in [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return int(v);
    };
    auto number = [&](const std::string& s, const char* column) {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(v))
        throw InputError(source, where, std::string(column) + " '" + s + "' is not a number");
      return v;
    };
    auto name = [&](const std::string& s, const char* column) {
      if (!isName(s))
        throw InputError(
            source, where,
            std::string(column) + " '" + s + "' is not a name of letters, digits, '-', '_' or '.'");
      return s;
    };
    StudyAnswer a;
    a.source = source;
    a.line = lineNo;
    a.participant = integer(f[0], "participant", 0, 1000000000);
    a.session = name(f[1], "session");
    a.trial = integer(f[2], "trial", 0, 1000000);
    a.practice = integer(f[3], "practice", 0, 1) == 1;
    a.dataset = name(f[4], "dataset");
    a.condition = name(f[5], "condition");
    if (f[6] != "max" && f[6] != "min")
      throw InputError(source, where, "task '" + f[6] + "' is not max or min");
    a.task = f[6] == "max" ? StudyTask::Max : StudyTask::Min;
    const bool timedOut = integer(f[12], "timed_out", 0, 1) == 1;
    a.answered = !timedOut;
    if (a.answered) {
      a.click = {number(f[7], "px"), number(f[8], "py")};
    } else if (!f[7].empty() || !f[8].empty()) {
      throw InputError(source, where, "a timed-out answer must leave px and py empty");
    }
    a.timeMs = number(f[11], "time_ms");
    if (a.timeMs < 0) throw InputError(source, where, "time_ms must not be negative");
    out.push_back(std::move(a));
  }
  if (!headerSeen)
    throw InputError(source, "", "empty file; expected the header '" + answersCsvHeader() + "'");
  return out;
}

int StudyManifest::datasetIndex(const std::string& id) const {
  for (size_t i = 0; i < datasets.size(); ++i)
    if (datasets[i].id == id) return int(i);
  return -1;
}

int StudyManifest::conditionIndex(const std::string& name) const {
  for (size_t i = 0; i < conditions.size(); ++i)
    if (conditions[i] == name) return int(i);
  return -1;
}

}  // namespace kinvis
