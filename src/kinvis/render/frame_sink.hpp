#pragma once
// Sinks: where rendered frames go (DESIGN.md "Sink"). PNG files or an ffmpeg process (MP4 H.264
// yuv420p, WebM VP9 for browsers without H.264, GIF with a generated palette) fed raw frames on stdin. Every output file is written
// under a temporary name and renamed by finish(), so a failure or Ctrl-C leaves no half file.
#include <memory>
#include <string>

#include "kinvis/render/image.hpp"

namespace kinvis {

/// Receives frames in order; finish() completes the output (destroying it unfinished discards it).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Takes the next frame; all frames must have the size given when the sink was made.
  virtual void write(const Image& frame) = 0;
  /// Completes and renames the output(s). Throws on failure.
  virtual void finish() = 0;
};

/// Kinds of output, chosen by the file name.
enum class SinkKind { Png, PngSequence, Mp4, Gif, Webm };

/// Settings of a sink.
struct SinkOptions {
  int width = 1024, height = 768;  ///< frame size, pixels
  int frames = 1;                  ///< frames that will be written
  double fps = 30;                 ///< frames per second of the sequence
  double gifFps = 0;               ///< GIF: output frame rate (frames are dropped); 0 = fps
  int gifWidth = 0;                ///< GIF: output width in pixels (scaled); 0 = frame width
};

/// The kind of output `path` names: .png (one frame), a pattern with one %d / %0Nd and .png,
/// .mp4, .webm or .gif. Throws InputError(path, ...) for anything else.
SinkKind sinkKindOf(const std::string& path);

/// Makes the sink for `path`, checking everything it can before any frame is rendered: the
/// extension, the directory, the frame count (one for a single .png), even sizes for MP4/WebM,
/// and that ffmpeg is installed. Throws InputError with what to change.
std::unique_ptr<FrameSink> makeFrameSink(const std::string& path, const SinkOptions& options);

/// Full path of the ffmpeg program (the KINVIS_FFMPEG variable, else ffmpeg on PATH), or "".
std::string findFfmpeg();

}  // namespace kinvis
