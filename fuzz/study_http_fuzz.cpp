// `kinvis study serve`'s request handling in process: the input is what a client sends on one
// connection (request line, headers, body); the server's own handler reads it from a socket pair
// and answers into it, in a study directory with a page and a small video. Results it stores go
// to that directory too. The handler lives in the command's source, included here whole.
#include <sys/socket.h>

#include <thread>

#include "../apps/kinvis/cmd_study_serve.cpp"
#include "fuzz_common.hpp"

namespace {

const std::filesystem::path& studyRoot() {
  static const std::filesystem::path root = [] {
    kinvis::fuzz::quiet();
    const std::filesystem::path dir = kinvis::fuzz::scratchDir() / "study";
    std::filesystem::create_directories(dir / "stimuli");
    std::ofstream(dir / "index.html") << "<!doctype html><title>study</title>\n";
    std::ofstream(dir / "stimuli" / "clip.webm") << std::string(5000, 'v');
    return dir;
  }();
  return root;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path& root = studyRoot();
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) return 0;
  // The client: sends everything, closes its sending side, reads the answer to the end.
  std::thread client([&] {
    size_t sent = 0;
    while (sent < size) {
      const ssize_t n = ::send(fds[0], data + sent, size - sent, MSG_NOSIGNAL);
      if (n <= 0) break;
      sent += size_t(n);
    }
    ::shutdown(fds[0], SHUT_WR);
    char buffer[65536];
    while (::recv(fds[0], buffer, sizeof buffer, 0) > 0) {
    }
  });
  kinvis::fuzz::expectInputErrorOnly([&] { kinvis::app::handle(fds[1], root); });
  ::shutdown(fds[1], SHUT_RDWR);
  client.join();
  ::close(fds[0]);
  ::close(fds[1]);
  return 0;
}
