#include "support/cli.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace ipomdpc::support {

namespace fs = std::filesystem;

double ProcessTreeCpuSeconds(pid_t pid) {
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  auto read_stat = [&](pid_t p, bool with_children) -> double {
    std::ifstream in("/proc/" + std::to_string(p) + "/stat");
    std::string line;
    if (!std::getline(in, line)) return -1;
    const size_t close = line.rfind(')');
    if (close == std::string::npos) return -1;
    std::istringstream rest(line.substr(close + 2));  // fields from 3 (state) on
    std::vector<std::string> f;
    for (std::string x; rest >> x;) f.push_back(x);
    if (f.size() < 15) return -1;
    // fields 14-17 (utime, stime, cutime, cstime) are f[11..14]
    double t = std::stod(f[11]) + std::stod(f[12]);
    if (with_children) t += std::stod(f[13]) + std::stod(f[14]);
    return t / tick;
  };
  double total = read_stat(pid, true);
  if (total < 0) return -1;
  std::ifstream kids("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  for (pid_t k; kids >> k;)
    if (double c = read_stat(k, true); c > 0) total += c;
  return total;
}

CliRun RunProgram(const std::string& program, const std::vector<std::string>& args, const CliOptions& opts) {
  using Clock = std::chrono::steady_clock;
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() /
                       ("ipomdpc_cli_run_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
  const fs::path out_path = dir / "out", err_path = dir / "err";
  const auto start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!opts.cwd.empty() && ::chdir(opts.cwd.c_str()) != 0) ::_exit(127);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  CliRun r;
  r.deadline = opts.sigint_after >= 0 ? -1 : opts.deadline;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  int status = 0;
  rusage usage{};
  bool killed = false;
  while (::wait4(pid, &status, WNOHANG, &usage) == 0) {
    if (r.deadline >= 0 && r.cpu_at_deadline < 0 && elapsed() >= r.deadline)
      r.cpu_at_deadline = ProcessTreeCpuSeconds(pid);
    if (opts.sigint_after >= 0 && r.sigint_at < 0 && elapsed() >= opts.sigint_after) {
      r.cpu_at_deadline = ProcessTreeCpuSeconds(pid);
      ::kill(pid, SIGINT);
      r.sigint_at = r.deadline = elapsed();
    }
    if (!killed && elapsed() >= opts.kill_after) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = elapsed();
  r.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  r.max_rss_kb = usage.ru_maxrss;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  fs::remove_all(dir);
  return r;
}

CliRun RunShell(const std::string& command_line, const CliOptions& opts) {
  return RunProgram("/bin/sh", {"-c", command_line}, opts);
}

}  // namespace ipomdpc::support
