#include "support/run_cli.hpp"

#include <fcntl.h>
#include <signal.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cedplan::testing {

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

CliResult runCli(const std::vector<std::string>& args) { return runCli(args, CliChildSetup{}); }

CliResult runCli(const std::vector<std::string>& args, const CliChildSetup& setup) {
  char out_name[] = "/tmp/cedplan-test-out-XXXXXX";
  char err_name[] = "/tmp/cedplan-test-err-XXXXXX";
  const int out_fd = mkstemp(out_name);
  const int err_fd = mkstemp(err_name);
  if (out_fd < 0 || err_fd < 0) throw std::runtime_error("mkstemp failed");
  std::vector<std::string> argv_strings{CEDPLAN_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  const pid_t pid = fork();
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDONLY);
    dup2(null_fd, 0);
    const int stdout_fd = setup.stdout_path ? open(setup.stdout_path->c_str(), O_WRONLY) : out_fd;
    if (stdout_fd < 0) _exit(126);
    dup2(stdout_fd, 1);
    dup2(err_fd, 2);
    if (setup.max_file_size) {
      signal(SIGXFSZ, SIG_IGN);  // stays ignored across execv
      const rlimit limit{*setup.max_file_size, *setup.max_file_size};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    }
    if (setup.max_address_space) {
      const rlimit limit{*setup.max_address_space, *setup.max_address_space};
      if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(126);
    }
    if (setup.user && (setgroups(0, nullptr) != 0 || setgid(*setup.user) != 0 || setuid(*setup.user) != 0)) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  close(out_fd);
  close(err_fd);
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out_name);
  result.err = slurp(err_name);
  std::remove(out_name);
  std::remove(err_name);
  return result;
}

}  // namespace cedplan::testing
