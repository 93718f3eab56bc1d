// `limbmatch serve ...` runs `limbmatch-serve ...` from the directory of this
// program (build tree and install alike put the two side by side). The
// process is replaced, not forked: its id, signals, stderr and exit code are
// the service's, as they were when the service lived in this program.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"

namespace limbmatch::cli {

namespace {

constexpr const char* kServiceProgram = "limbmatch-serve";

}  // namespace

void add_serve(CLI::App& app) {
  // Only listed here: main() hands `serve` and everything after it to
  // run_serve() before parsing, so `limbmatch serve --help` is the service's.
  app.add_subcommand("serve",
                     "Run the solver service: design jobs and small calls over HTTP "
                     "(README \"Service\"; the program limbmatch-serve)");
}

int run_serve(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    std::cerr << "limbmatch: serve: cannot find this program's directory (/proc/self/exe: "
              << ec.message() << ")\n";
    return 1;
  }
  const std::string program = (self.parent_path() / kServiceProgram).string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(kServiceProgram));
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(program.c_str(), args.data());
  const int err = errno;  // execv returns only on failure
  std::cerr << "limbmatch: serve: cannot run " << program << " (" << std::strerror(err)
            << "): the service is the program limbmatch-serve, installed beside limbmatch\n";
  return 1;
}

}  // namespace limbmatch::cli
