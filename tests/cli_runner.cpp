#include "tests/cli_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace sphereflake::test {
namespace {

std::string quoted(const std::string& arg) {
    std::string q = "'";
    for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

CliRun run_cli(const std::filesystem::path& dir, const std::vector<std::string>& args) {
    std::string command = "cd " + quoted(dir.string()) + " && " + quoted(SPHEREFLAKE_CLI);
    for (const std::string& a : args) command += " " + quoted(a);
    const std::filesystem::path out = dir / ".out", err = dir / ".err";
    command += " >" + quoted(out.string()) + " 2>" + quoted(err.string()) + " </dev/null";
    const int status = std::system(command.c_str());
    CliRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return run;
}

namespace {

/// What a forked child needs, prepared before the fork: a child of a threaded process may
/// only make system calls (another thread could hold the allocator's lock).
struct Exec {
    std::string dir, out, err;
    std::vector<std::string> args;
    std::vector<char*> argv;
    Exec(const std::filesystem::path& d, const std::vector<std::string>& a, std::string o,
         std::string e)
        : dir(d.string()), out(std::move(o)), err(std::move(e)), args(a) {
        argv.push_back(const_cast<char*>(SPHEREFLAKE_CLI));
        for (std::string& arg : args) argv.push_back(arg.data());
        argv.push_back(nullptr);
    }
    /// In the child: the working folder, the streams, clean signals, then the binary.
    [[noreturn]] void run() {
        if (::chdir(dir.c_str()) != 0) ::_exit(126);
        const int in_fd = ::open("/dev/null", O_RDONLY);
        const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(126);
        ::dup2(in_fd, 0);
        ::dup2(out_fd, 1);
        ::dup2(err_fd, 2);
        // Every signal at its default, none blocked, whatever the test runner set: the
        // program meets them as it would from a shell (SIGXFSZ, say, ends it unless it
        // handles it itself).
        for (int signal_number = 1; signal_number < NSIG; ++signal_number)
            ::signal(signal_number, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::execv(SPHEREFLAKE_CLI, argv.data());
        ::_exit(127);
    }
};

}  // namespace

CliRun run_cli_in_child(const std::filesystem::path& dir, const std::vector<std::string>& args,
                        const std::function<void()>& in_child) {
    // The streams go outside `dir`, so a file size limit does not cut them.
    const std::string out = (dir.parent_path() / (dir.filename().string() + ".out")).string();
    const std::string err = (dir.parent_path() / (dir.filename().string() + ".err")).string();
    Exec exec(dir, args, out, err);
    const pid_t pid = ::fork();
    if (pid == 0) {
        in_child();
        exec.run();
    }
    const int code = wait_cli(pid);
    CliRun run{code >= 128 ? -1 : code, read_text(out), read_text(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return run;
}

CliRun run_cli_with_file_limit(const std::filesystem::path& dir,
                               const std::vector<std::string>& args, std::size_t bytes) {
    return run_cli_in_child(dir, args, [bytes] {
        const rlimit limit{bytes, bytes};
        ::setrlimit(RLIMIT_FSIZE, &limit);
    });
}

CliRun run_cli_with_stdout(const std::filesystem::path& dir,
                           const std::vector<std::string>& args,
                           const std::string& stdout_path) {
    const std::string err = (dir.parent_path() / (dir.filename().string() + ".err")).string();
    Exec exec(dir, args, stdout_path, err);
    const pid_t pid = ::fork();
    if (pid == 0) exec.run();
    CliRun run{wait_cli(pid), "", read_text(err)};
    std::filesystem::remove(err);
    return run;
}

CliRun run_cli_and_signal(const std::filesystem::path& dir,
                          const std::vector<std::string>& args, std::chrono::microseconds delay,
                          int signal_number) {
    const std::string out = (dir.parent_path() / (dir.filename().string() + ".out")).string();
    const std::string err = (dir.parent_path() / (dir.filename().string() + ".err")).string();
    Exec exec(dir, args, out, err);
    const pid_t pid = ::fork();
    if (pid == 0) exec.run();
    std::this_thread::sleep_for(delay);
    ::kill(pid, signal_number);  // too late is fine: the run has ended, and says how
    CliRun run{wait_cli(pid), read_text(out), read_text(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return run;
}

pid_t start_cli(const std::filesystem::path& dir, const std::vector<std::string>& args) {
    Exec exec(dir, args, "/dev/null", "/dev/null");
    const pid_t pid = ::fork();
    if (pid == 0) exec.run();
    return pid;
}

int wait_cli(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

std::vector<std::string> temporaries_in(const std::filesystem::path& dir) {
    std::vector<std::string> found;
    std::error_code error;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, error);
         it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
        if (error) break;
        if (it->path().filename().string().find(".tmp") != std::string::npos)
            found.push_back(it->path().string());
    }
    return found;
}

std::size_t line_count(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace sphereflake::test
