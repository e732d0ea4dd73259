#include "solve/controller/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace ipomdpc::solve::controller {

namespace {

// The child's side: runs `work`, writes (count, value, x) to `fd`, exits without running atexit
// handlers or flushing stdio (the parent owns those).
[[noreturn]] void RunChild(const std::function<ChildResult()>& work, int fd, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the compiler
  if (::getppid() != parent) ::_exit(1);
  ::signal(SIGINT, SIG_IGN);  // the parent decides; it kills this process
  const ChildResult r = work();
  const uint64_t count = r.x.size();
  std::string buf(sizeof count + sizeof r.value + count * sizeof(double), '\0');
  std::memcpy(buf.data(), &count, sizeof count);
  std::memcpy(buf.data() + sizeof count, &r.value, sizeof r.value);
  if (count) std::memcpy(buf.data() + sizeof count + sizeof r.value, r.x.data(), count * sizeof(double));
  for (size_t done = 0; done < buf.size();) {
    const ssize_t w = ::write(fd, buf.data() + done, buf.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) ::_exit(1);
    done += static_cast<size_t>(w);
  }
  ::_exit(0);
}

// The parent's side: reads the child's pipe until EOF, or kills the child `grace` after `stop`.
// Returns the bytes read, or nullopt when the child was killed.
std::optional<std::string> ReadChild(int fd, pid_t pid, const core::StopControl& stop,
                                     std::chrono::milliseconds grace) {
  std::string buf;
  std::optional<core::StopControl::Clock::time_point> stop_seen;
  for (;;) {
    if (stop.ShouldStop()) {
      const auto now = core::StopControl::Clock::now();
      if (!stop_seen) stop_seen = now;
      if (now - *stop_seen >= grace) {
        ::kill(pid, SIGKILL);
        return std::nullopt;
      }
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 20);
    if (ready < 0 && errno != EINTR) return buf;
    if (ready <= 0) continue;
    char chunk[65536];
    const ssize_t r = ::read(fd, chunk, sizeof chunk);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return buf;  // EOF (or an error: what was read is checked below)
    buf.append(chunk, static_cast<size_t>(r));
  }
}

}  // namespace

std::optional<ChildResult> RunInChildProcess(const std::function<ChildResult()>& work, const core::StopControl& stop,
                                             std::chrono::milliseconds grace) {
  int fds[2];
  if (::pipe(fds) != 0) return work();
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return work();
  }
  if (pid == 0) {
    ::close(fds[0]);
    RunChild(work, fds[1], parent);
  }
  ::close(fds[1]);
  const std::optional<std::string> buf = ReadChild(fds[0], pid, stop, grace);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  uint64_t count = 0;
  if (!buf || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || buf->size() < sizeof count + sizeof(double))
    return std::nullopt;
  std::memcpy(&count, buf->data(), sizeof count);
  if (buf->size() != sizeof count + sizeof(double) + count * sizeof(double)) return std::nullopt;
  ChildResult out;
  std::memcpy(&out.value, buf->data() + sizeof count, sizeof(double));
  out.x.resize(count);
  if (count) std::memcpy(out.x.data(), buf->data() + sizeof count + sizeof(double), count * sizeof(double));
  return out;
}

}  // namespace ipomdpc::solve::controller
