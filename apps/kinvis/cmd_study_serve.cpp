// kinvis study serve DIR: a tiny HTTP server on localhost for a study directory. It serves the
// page and stimuli (GET/HEAD, byte ranges for the videos) and stores the answers the page POSTs
// to /results as DIR/results/pNNN-SESSION.csv. One thread per connection; Ctrl-C stops it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "cmd_study.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"

namespace kinvis::app {

namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) {
  gStop = 1;
}

constexpr size_t kMaxHeader = 64 * 1024;
constexpr size_t kMaxBody = 16 * 1024 * 1024;

struct Request {
  std::string method, target, path, query;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
};

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool sendAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= size_t(n);
  }
  return true;
}

void respond(int fd, int status, const std::string& reason, const std::string& type,
             const std::string& body, const std::string& extraHeaders = "", bool headOnly = false,
             size_t contentLength = std::string::npos) {
  std::string head =
      "HTTP/1.1 " + std::to_string(status) + " " + reason + "\r\nContent-Type: " + type +
      "\r\nContent-Length: " +
      std::to_string(contentLength == std::string::npos ? body.size() : contentLength) +
      "\r\nCache-Control: no-store\r\nConnection: close\r\n" + extraHeaders + "\r\n";
  sendAll(fd, head.data(), head.size());
  if (!headOnly) sendAll(fd, body.data(), body.size());
}

void respondError(int fd, int status, const std::string& reason, const std::string& message) {
  // Messages quote the request (its path, a CSV line): bytes that are not UTF-8 are replaced, as
  // dump() would otherwise throw, out of the connection's thread, and end the server
  // (fuzz_study_http).
  respond(fd, status, reason, "application/json",
          nlohmann::json{{"error", message}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

// Reads one request (headers and a Content-Length body); false on a malformed or stalled one.
bool readRequest(int fd, Request& r, std::string& error) {
  std::string data;
  char buffer[16384];
  size_t headerEnd = std::string::npos;
  while ((headerEnd = data.find("\r\n\r\n")) == std::string::npos) {
    if (data.size() > kMaxHeader) return error = "request header too large", false;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return error = "connection closed", false;
    data.append(buffer, size_t(n));
  }
  std::istringstream head(data.substr(0, headerEnd));
  std::string line, version;
  std::getline(head, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::istringstream requestLine(line);
  if (!(requestLine >> r.method >> r.target >> version) || r.target.empty() || r.target[0] != '/')
    return error = "malformed request line", false;
  while (std::getline(head, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    r.headers[lower(line.substr(0, colon))] = value;
  }
  const size_t q = r.target.find('?');
  r.path = r.target.substr(0, q);
  r.query = q == std::string::npos ? "" : r.target.substr(q + 1);
  r.body = data.substr(headerEnd + 4);
  if (auto it = r.headers.find("content-length"); it != r.headers.end()) {
    char* end = nullptr;
    const unsigned long long length = std::strtoull(it->second.c_str(), &end, 10);
    if (*end != '\0' || length > kMaxBody) return error = "bad or too large Content-Length", false;
    while (r.body.size() < length) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return error = "body shorter than Content-Length", false;
      r.body.append(buffer, size_t(n));
    }
    r.body.resize(length);
  }
  return true;
}

// Decodes %XX escapes (and '+' as a space in query strings); ok = false on a broken escape.
std::string percentDecode(const std::string& s, bool& ok, bool query = false) {
  std::string out;
  ok = true;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += query && s[i] == '+' ? ' ' : s[i];
    } else if (i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
               std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      ok = false;
    }
  }
  return out;
}

std::map<std::string, std::string> parseQuery(const std::string& query) {
  std::map<std::string, std::string> out;
  std::stringstream ss(query);
  for (std::string pair; std::getline(ss, pair, '&');) {
    const size_t eq = pair.find('=');
    bool ok = true;
    out[percentDecode(pair.substr(0, eq), ok, true)] =
        eq == std::string::npos ? "" : percentDecode(pair.substr(eq + 1), ok, true);
  }
  return out;
}

std::string contentType(const fs::path& p) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".webm", "video/webm"},
      {".mp4", "video/mp4"},
      {".gif", "image/gif"},
      {".csv", "text/csv; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"}};
  auto it = types.find(lower(p.extension().string()));
  return it == types.end() ? "application/octet-stream" : it->second;
}

void serveFile(int fd, const Request& r, const fs::path& root) {
  bool ok = true;
  std::string rel = percentDecode(r.path, ok).substr(1);
  if (rel.empty()) rel = "index.html";
  const fs::path relPath = fs::path(rel).lexically_normal();
  bool safe = ok && rel.find('\0') == std::string::npos && !relPath.is_absolute();
  for (const fs::path& part : relPath) safe = safe && !part.empty() && part.string()[0] != '.';
  const fs::path file = root / relPath;
  std::error_code ec;
  if (!safe || !fs::is_regular_file(file, ec))
    return respondError(fd, 404, "Not Found", "no such file: /" + rel);
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  const bool head = r.method == "HEAD";
  // Byte ranges (bytes=A-B or bytes=A-), which browsers use to stream and loop videos.
  if (auto it = r.headers.find("range");
      it != r.headers.end() && it->second.rfind("bytes=", 0) == 0) {
    const std::string spec = it->second.substr(6);
    const size_t dash = spec.find('-');
    char* end = nullptr;
    const unsigned long long first = std::strtoull(spec.substr(0, dash).c_str(), &end, 10);
    unsigned long long last = data.empty() ? 0 : data.size() - 1;
    if (dash != std::string::npos && dash + 1 < spec.size())
      last =
          std::min<unsigned long long>(last, std::strtoull(spec.c_str() + dash + 1, nullptr, 10));
    if (dash == std::string::npos || dash == 0 || first >= data.size() || last < first) {
      return respond(fd, 416, "Range Not Satisfiable", "text/plain", "",
                     "Content-Range: bytes */" + std::to_string(data.size()) + "\r\n");
    }
    const std::string part = data.substr(size_t(first), size_t(last - first + 1));
    return respond(fd, 206, "Partial Content", contentType(file), head ? "" : part,
                   "Accept-Ranges: bytes\r\nContent-Range: bytes " + std::to_string(first) + "-" +
                       std::to_string(last) + "/" + std::to_string(data.size()) + "\r\n",
                   head, part.size());
  }
  respond(fd, 200, "OK", contentType(file), head ? "" : data, "Accept-Ranges: bytes\r\n", head,
          data.size());
}

bool isSessionName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') return false;
  return true;
}

void storeResults(int fd, const Request& r, const fs::path& root) {
  auto q = parseQuery(r.query);
  const std::string session = q["session"];
  char* end = nullptr;
  const long participant = std::strtol(q["participant"].c_str(), &end, 10);
  if (q["participant"].empty() || *end != '\0' || participant < 0 || participant > 1000000000 ||
      !isSessionName(session))
    return respondError(fd, 400, "Bad Request", "expected /results?participant=N&session=ID");
  std::vector<StudyAnswer> answers;
  try {
    answers = parseAnswersCsv(r.body, "posted results");
  } catch (const InputError& e) {
    return respondError(fd, 400, "Bad Request", e.what());
  }
  char name[128];
  std::snprintf(name, sizeof name, "p%03ld-%s.csv", participant, session.c_str());
  const fs::path dir = root / "results";
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    static std::mutex writing;  // temporary names are per process: one results write at a time
    const std::lock_guard<std::mutex> lock(writing);
    writeFileAtomic((dir / name).string(), r.body);
  } catch (const std::exception& e) {
    return respondError(fd, 500, "Internal Server Error", e.what());
  }
  log::info(std::string("study: stored results/") + name + " (" + std::to_string(answers.size()) +
            " answers)");
  respond(fd, 200, "OK", "application/json",
          nlohmann::json{{"saved", std::string("results/") + name}, {"answers", answers.size()}}
                  .dump() +
              "\n");
}

void handle(int fd, const fs::path& root) {
  Request r;
  std::string error;
  if (!readRequest(fd, r, error)) return respondError(fd, 400, "Bad Request", error);
  if (r.path == "/results" && r.method == "POST") return storeResults(fd, r, root);
  if (r.method == "GET" || r.method == "HEAD") return serveFile(fd, r, root);
  respondError(fd, 405, "Method Not Allowed", "only GET, HEAD and POST /results");
}

struct ServeCli {
  std::string dir;
  std::string host = "127.0.0.1";
  int port = 8000;
};

void runServe(const ServeCli& cli) {
  const fs::path root = fs::absolute(cli.dir);
  if (!fs::is_regular_file(root / kStudyManifestName))
    throw InputError(cli.dir, "",
                     "not a study directory (no study.json; make one with kinvis study generate)");
  readManifest(root.string());  // a broken manifest fails now, not in the participant's browser
  in_addr address{};
  if (inet_pton(AF_INET, cli.host.c_str(), &address) != 1)
    throw InputError("--host", "", "'" + cli.host + "' is not an IPv4 address (e.g. 127.0.0.1)");
  const int server = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (server < 0) throw std::runtime_error("socket failed");
  const int one = 1;
  setsockopt(server, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(uint16_t(cli.port));
  sa.sin_addr = address;
  if (::bind(server, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
      ::listen(server, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(server);
    throw InputError("--port", "", std::to_string(cli.port) + " on " + cli.host + ": " + why);
  }
  socklen_t len = sizeof sa;
  getsockname(server, reinterpret_cast<sockaddr*>(&sa), &len);
  std::printf("kinvis study: serving %s at http://%s:%d/ (Ctrl-C to stop)\n", root.string().c_str(),
              cli.host.c_str(), int(ntohs(sa.sin_port)));
  std::fflush(stdout);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  while (!gStop) {
    pollfd p{server, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const int client = ::accept4(server, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    timeval timeout{10, 0};  // a stalled client gives up after 10 s
    setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    setsockopt(client, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
    // One thread per connection: a browser's idle preconnection must not hold up the others.
    // Requests share nothing but the file system (each session stores its own results file).
    std::thread([client, root] {
      try {
        handle(client, root);
      } catch (const std::exception& e) {  // never out of the thread: that would end the server
        log::warning(std::string("study: request failed: ") + e.what());
      }
      ::shutdown(client, SHUT_WR);
      ::close(client);
    }).detach();
  }
  ::close(server);
  std::printf("kinvis study: stopped\n");
}

}  // namespace

void addStudyServeCommand(CLI::App& study) {
  auto cli = std::make_shared<ServeCli>();
  CLI::App* cmd = study.add_subcommand(
      "serve", "serve a study directory on localhost and store the answers the page posts");
  cmd->add_option("dir", cli->dir, "the study directory (made by kinvis study generate)")
      ->required();
  cmd->add_option("--port", cli->port, "TCP port (default 8000; 0 = any free port, printed)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", cli->host,
                  "IPv4 address to listen on (default 127.0.0.1, this machine only)");
  cmd->callback([cli] { runServe(*cli); });
}

}  // namespace kinvis::app
