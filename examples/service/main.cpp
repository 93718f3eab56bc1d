// limbmatch's solver service inside another program: served on a free
// loopback port from a thread of its own, asked for its health over a plain
// socket, stopped.
//
//   limbmatch_embedded_service DATA_DIR
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <thread>

#include <limbmatch/service/service.hpp>

// One HTTP/1.1 request on a fresh connection; the whole answer.
std::string ask(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<unsigned short>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string answer;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::read(fd, buf, sizeof buf)) > 0) answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return answer;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: limbmatch_embedded_service DATA_DIR\n");
    return 2;
  }
  limbmatch::service::ServiceOptions options;
  options.data_dir = argv[1];
  options.port = 0;  // any free port
  options.quiet = true;
  limbmatch::service::Service service(options);
  std::thread server([&service] { service.run(); });
  const std::string answer =
      ask(service.port(), "GET /v1/health HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  std::printf("status line: %s\n", answer.substr(0, answer.find("\r\n")).c_str());
  std::printf("health: %s\n", answer.find("\"status\": \"ok\"") != std::string::npos ? "ok" : "missing");
  service.stop();
  server.join();
  std::printf("stopped\n");
  return 0;
}
