// MP4 and GIF through an ffmpeg child process fed raw RGB frames on its stdin.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/render/sink_internal.hpp"

namespace kinvis {

namespace {
std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

class FfmpegSink final : public FrameSink {
 public:
  FfmpegSink(const std::string& path, const SinkOptions& options, SinkKind kind)
      : file_(path), options_(options) {
    const std::string ffmpeg = findFfmpeg();
    if (ffmpeg.empty())
      throw InputError("ffmpeg", "", "not found on PATH; install ffmpeg (Debian: apt-get install "
                                     "ffmpeg) to write " + std::string(kind == SinkKind::Mp4 ? "MP4" : kind == SinkKind::Webm ? "WebM" : "GIF"));
    std::vector<std::string> args{ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                  "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
                                  std::to_string(options.width) + "x" + std::to_string(options.height),
                                  "-r", number(options.fps), "-i", "-"};
    if (kind == SinkKind::Mp4) {
      for (const char* a : {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                            "yuv420p", "-movflags", "+faststart"})
        args.push_back(a);
    } else if (kind == SinkKind::Webm) {
      // VP9 in WebM plays in every browser, Debian's Chromium included (it may lack H.264).
      // Realtime speed 8 encodes ~55 frames/s at 512x512 on two cores; "good" was ten times slower
      // for the same look (moving particles are costly to code whatever the preset).
      for (const char* a : {"-c:v", "libvpx-vp9", "-pix_fmt", "yuv420p", "-b:v", "0", "-crf", "28",
                            "-deadline", "realtime", "-cpu-used", "8", "-row-mt", "1"})
        args.push_back(a);
    } else {
      std::string filter;
      if (options.gifFps > 0) filter += "fps=" + number(options.gifFps) + ",";
      if (options.gifWidth > 0) filter += "scale=" + std::to_string(options.gifWidth) + ":-1:flags=lanczos,";
      filter += "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4";
      for (const std::string& a : {std::string("-vf"), filter, std::string("-loop"), std::string("0")})
        args.push_back(a);
    }
    args.push_back(file_.tempPath());
    start(args);
  }

  ~FfmpegSink() override {
    if (pid_ > 0) {
      if (fd_ >= 0) close(fd_);
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    // file_ (declared first) then removes the temporary.
  }

  void write(const Image& frame) override {
    KINVIS_CHECK(frame.width == options_.width && frame.height == options_.height,
                 "frame size differs from the sink's");
    const uint8_t* p = frame.rgb.data();
    size_t left = frame.rgb.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("ffmpeg stopped reading frames (see its message above)");
      p += n;
      left -= size_t(n);
    }
  }

  void finish() override {
    close(fd_);
    fd_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error("ffmpeg failed while writing " + file_.path());
    file_.commit();
  }

 private:
  void start(const std::vector<std::string>& args) {
    signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must give EPIPE, not kill kinvis
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      setpgid(0, 0);  // Ctrl-C goes to kinvis only; kinvis stops ffmpeg and removes the file
      dup2(fds[0], 0);
      const int devnull = open("/dev/null", O_WRONLY);
      if (devnull >= 0) dup2(devnull, 1);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[0]);
    fd_ = fds[1];
  }

  AtomicFile file_;
  SinkOptions options_;
  pid_t pid_ = -1;
  int fd_ = -1;
};
}  // namespace

std::unique_ptr<FrameSink> makeFfmpegSink(const std::string& path, const SinkOptions& options,
                                          SinkKind kind) {
  if ((kind == SinkKind::Mp4 || kind == SinkKind::Webm) && (options.width % 2 || options.height % 2))
    throw ParameterError("size", "", std::string(kind == SinkKind::Mp4 ? "MP4 (H.264" : "WebM (VP9") +
                                       " yuv420p) needs an even width and height, got " +
                                       std::to_string(options.width) + "x" +
                                       std::to_string(options.height));
  return std::make_unique<FfmpegSink>(path, options, kind);
}

}  // namespace kinvis
