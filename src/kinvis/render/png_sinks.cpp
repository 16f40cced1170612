// PNG sinks: one frame to one file, or a numbered sequence from a printf-style pattern.
#include <cstdio>
#include <memory>
#include <vector>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/sink_internal.hpp"

namespace kinvis {

namespace {
class SinglePngSink final : public FrameSink {
 public:
  explicit SinglePngSink(std::string path) : path_(std::move(path)) { AtomicFile check(path_); }
  void write(const Image& frame) override { last_ = frame; }
  void finish() override {
    if (last_.width > 0) writePng(last_, path_);
  }

 private:
  std::string path_;
  Image last_;
};

class PngSequenceSink final : public FrameSink {
 public:
  explicit PngSequenceSink(std::string pattern) : pattern_(std::move(pattern)) {
    AtomicFile check(fileName(0));
  }
  // Each frame is complete when it appears (written atomically), so an interrupted run leaves
  // only whole frames.
  void write(const Image& frame) override { writePng(frame, fileName(next_++)); }
  void finish() override {}

 private:
  std::string fileName(int index) const {
    std::vector<char> buffer(pattern_.size() + 32);
    std::snprintf(buffer.data(), buffer.size(), pattern_.c_str(), index);
    return buffer.data();
  }
  std::string pattern_;
  int next_ = 0;
};
}  // namespace

std::unique_ptr<FrameSink> makePngSink(const std::string& path, const SinkOptions& options,
                                       bool sequence) {
  if (!sequence && options.frames != 1)
    throw InputError(path, "", "a single .png holds one frame (asked for " +
                                   std::to_string(options.frames) +
                                   "); use a pattern like frames/%04d.png, or .mp4 / .gif");
  if (sequence) return std::make_unique<PngSequenceSink>(path);
  return std::make_unique<SinglePngSink>(path);
}

}  // namespace kinvis
