#include "kinvis/render/frame_sink.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "kinvis/core/error.hpp"
#include "kinvis/render/sink_internal.hpp"

namespace kinvis {

namespace {
std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

SinkKind sinkKindOf(const std::string& path) {
  const std::string expected =
      "expected an output ending in .mp4, .webm, .gif, .png or a pattern like frames/%04d.png";
  if (path.empty()) throw InputError("-o", "", "no output file given; " + expected);
  const std::string ext = lowerExtension(path);
  const size_t percents = size_t(std::count(path.begin(), path.end(), '%'));
  if (ext == ".png") {
    if (percents == 0) return SinkKind::Png;
    static const std::regex pattern("^[^%]*%0?[0-9]?d[^%]*$");
    if (percents == 1 && std::regex_match(path, pattern)) return SinkKind::PngSequence;
    throw InputError(path, "", "a frame pattern needs exactly one %d or %0Nd (e.g. frames/%04d.png)");
  }
  if (percents != 0) throw InputError(path, "", "'%' is only allowed in a .png frame pattern");
  if (ext == ".mp4") return SinkKind::Mp4;
  if (ext == ".gif") return SinkKind::Gif;
  if (ext == ".webm") return SinkKind::Webm;
  throw InputError(path, "", "unknown output type '" + ext + "'; " + expected);
}

std::string findFfmpeg() {
  if (const char* env = std::getenv("KINVIS_FFMPEG"); env && *env)
    return access(env, X_OK) == 0 ? env : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(start, end - start);
    start = end + 1;
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

std::unique_ptr<FrameSink> makeFrameSink(const std::string& path, const SinkOptions& options) {
  const SinkKind kind = sinkKindOf(path);
  if (options.frames < 1) throw ParameterError("frames", "", "must be at least 1");
  if (!(options.fps > 0 && options.fps <= 240)) throw ParameterError("fps", "", "must be in (0, 240]");
  switch (kind) {
    case SinkKind::Png: return makePngSink(path, options, false);
    case SinkKind::PngSequence: return makePngSink(path, options, true);
    case SinkKind::Mp4:
    case SinkKind::Webm:
    case SinkKind::Gif: return makeFfmpegSink(path, options, kind);
  }
  return nullptr;
}

}  // namespace kinvis
