#pragma once
// Constructors of the concrete sinks, used by makeFrameSink (frame_sink.cpp).
#include <memory>
#include <string>

#include "kinvis/render/frame_sink.hpp"

namespace kinvis {

/// One .png (sequence = false) or a numbered pattern (sequence = true).
std::unique_ptr<FrameSink> makePngSink(const std::string& path, const SinkOptions& options,
                                       bool sequence);
/// MP4 or GIF through an ffmpeg child process.
std::unique_ptr<FrameSink> makeFfmpegSink(const std::string& path, const SinkOptions& options,
                                          SinkKind kind);

}  // namespace kinvis
