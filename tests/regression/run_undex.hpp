// Runs the `undex` executable (UNDEX_EXE) from a regression test: fork + exec with stdout and
// stderr in a log file, the exit code back. Shared by the executable-level tests.
#pragma once
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace undex::test {

namespace fs = std::filesystem;

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Starts `undex args...` with stdout and stderr in `log`; files it writes may not grow beyond
// `fsize` bytes (SIGXFSZ ignored: writes fail with EFBIG, as on a full disk).
inline pid_t spawn(const std::vector<std::string>& args, const fs::path& log,
                   rlim_t fsize = RLIM_INFINITY) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    if (fsize != RLIM_INFINITY) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit rl{fsize, fsize};
      setrlimit(RLIMIT_FSIZE, &rl);
    }
    std::vector<char*> argv{const_cast<char*>(UNDEX_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(UNDEX_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

// Exit code, or 200 + signal if killed.
inline int waitFor(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 200 + WTERMSIG(status);
}

// Waits until `file` exists while `pid` runs; false if the child ended first (it is then reaped)
// or after `limit`.
inline bool waitForFile(pid_t pid, const fs::path& file,
                        std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < limit) {
    if (fs::exists(file)) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

inline int run(const std::vector<std::string>& args, const fs::path& log,
               rlim_t fsize = RLIM_INFINITY) {
  return waitFor(spawn(args, log, fsize));
}

}  // namespace undex::test
