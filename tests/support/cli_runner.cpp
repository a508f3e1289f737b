#include "tests/support/cli_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

namespace fsdiff::test {

namespace {

struct Child {
    pid_t pid;
    int out_fd;
};

Child spawn(const std::vector<std::string>& args) {
    // Everything the child needs is built before fork(): tests spawn from
    // several threads, and a child of a multithreaded process may call only
    // async-signal-safe functions before execv (a malloc there can wait
    // forever on a lock another thread held at the fork; it did, under
    // ASan).
    std::string exe = FSDIFF_CLI_PATH;
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    argv.push_back(exe.data());
    for (auto& a : copy)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    // Close-on-exec: a child spawned at the same time by another thread
    // must not hold this pipe open (its reader would wait for that child).
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0)
        throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid < 0)
        throw std::runtime_error("fork failed");
    if (pid == 0) {
        dup2(fds[1], STDOUT_FILENO);
        dup2(fds[1], STDERR_FILENO);
        close(fds[0]);
        close(fds[1]);
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0)
            dup2(devnull, STDIN_FILENO);
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    close(fds[1]);
    return {pid, fds[0]};
}

CliResult finish(const Child& child) {
    CliResult r;
    char buf[4096];
    ssize_t n;
    while ((n = read(child.out_fd, buf, sizeof buf)) > 0)
        r.output.append(buf, static_cast<std::size_t>(n));
    close(child.out_fd);
    int status = 0;
    waitpid(child.pid, &status, 0);
    if (WIFEXITED(status))
        r.exit_code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
        r.exit_code = 128 + WTERMSIG(status);
    return r;
}

}  // namespace

CliResult run_cli(const std::vector<std::string>& args) {
    return finish(spawn(args));
}

CliResult run_cli_interrupted(const std::vector<std::string>& args, const std::string& marker) {
    const Child child = spawn(args);
    std::string seen;
    char buf[4096];
    ssize_t n;
    while (seen.find(marker) == std::string::npos && (n = read(child.out_fd, buf, sizeof buf)) > 0)
        seen.append(buf, static_cast<std::size_t>(n));
    if (seen.find(marker) != std::string::npos)
        kill(child.pid, SIGINT);
    CliResult r = finish(child);
    r.output = seen + r.output;
    return r;
}

std::string temp_dir(const std::string& name) {
    namespace fs = std::filesystem;
    // The test process's own root, removed with everything under it when the
    // process exits (ctest runs every test case in a process of its own, and
    // a test that fails half-way would otherwise leave its files behind).
    struct Root {
        fs::path path = fs::temp_directory_path() / ("fsdiff_tests_" + std::to_string(getpid()));
        ~Root() {
            std::error_code ignored;
            fs::remove_all(path, ignored);
        }
    };
    static const Root root;
    const fs::path dir = root.path / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

std::string source_path(const std::string& relative) {
    return std::string(FSDIFF_SOURCE_DIR) + "/" + relative;
}

}  // namespace fsdiff::test
