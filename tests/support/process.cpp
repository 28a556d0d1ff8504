#include "support/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <thread>

extern char** environ;

namespace edubpt::testing {
namespace {

// A temporary file for one of the child's outputs, unlinked at once: the
// descriptor is all there is of it, and nothing is left behind.
class CaptureFile {
public:
    CaptureFile() {
        std::string name = (std::filesystem::temp_directory_path() / "edubpt-process-XXXXXX").string();
        fd_ = ::mkostemp(name.data(), O_CLOEXEC);
        if (fd_ >= 0) ::unlink(name.c_str());
    }
    CaptureFile(const CaptureFile&) = delete;
    CaptureFile& operator=(const CaptureFile&) = delete;
    ~CaptureFile() {
        if (fd_ >= 0) ::close(fd_);
    }
    int fd() const { return fd_; }
    std::string text() const {
        std::string text;
        char buffer[1 << 16];
        for (ssize_t got; (got = ::pread(fd_, buffer, sizeof buffer, off_t(text.size()))) > 0;) text.append(buffer, got);
        return text;
    }

private:
    int fd_ = -1;
};

// This process's environment with `env` set in it, as NAME=value strings.
std::vector<std::string> environment_with(const std::vector<std::pair<std::string, std::string>>& env) {
    std::vector<std::string> all;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        const std::string name = entry.substr(0, entry.find('='));
        const bool replaced = std::any_of(env.begin(), env.end(), [&](const auto& set) { return set.first == name; });
        if (!replaced) all.push_back(entry);
    }
    for (const auto& [name, value] : env) all.push_back(name + "=" + value);
    return all;
}

// The null-terminated array of C strings that exec takes.
std::vector<char*> c_strings(std::vector<std::string>& strings) {
    std::vector<char*> pointers;
    for (std::string& s : strings) pointers.push_back(s.data());
    pointers.push_back(nullptr);
    return pointers;
}

// Start the child: stdin from /dev/null, stdout and stderr into the capture files,
// in options.cwd, with the default handling of the signals a test sends it.
pid_t spawn(const std::string& program, const std::vector<std::string>& args, const ProcessOptions& options,
            const CaptureFile& out, const CaptureFile& err) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out.fd(), 1);
    posix_spawn_file_actions_adddup2(&actions, options.merge_stderr ? out.fd() : err.fd(), 2);
    if (!options.cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, options.cwd.c_str());
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<std::string> argv = {program};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<std::string> envp = environment_with(options.env);
    pid_t pid = -1;
    const int rc = posix_spawnp(&pid, program.c_str(), &actions, &attributes, c_strings(argv).data(),
                                c_strings(envp).data());
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
}

// While the child runs: the test's callback, then the signals whose time has come.
void act_while_running(pid_t pid, const ProcessOptions& options, ProcessResult& r) {
    if (options.while_running) options.while_running(r.seconds);
    while (r.signals_sent < int(options.signals.size()) && r.seconds >= options.signals[r.signals_sent].after_seconds)
        ::kill(pid, options.signals[r.signals_sent++].number);
}

// Wait for the child to end (watching it if the options ask for a deadline, signals
// or a callback); its wait status, its resource usage and its time go into `r`.
void wait_for(pid_t pid, const ProcessOptions& options, ProcessResult& r) {
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const bool watch = options.timeout_seconds > 0 || !options.signals.empty() || options.while_running;
    int raw = 0;
    rusage usage{};
    for (;;) {
        const pid_t done = ::wait4(pid, &raw, watch ? WNOHANG : 0, &usage);
        r.seconds = elapsed();
        if (done == pid || (done < 0 && errno != EINTR)) break;
        if (!watch) continue;
        if (options.timeout_seconds > 0 && r.seconds > options.timeout_seconds && !r.timed_out) {
            r.timed_out = true;
            ::kill(pid, SIGKILL);
        }
        if (!r.timed_out) act_while_running(pid, options, r);
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    r.exited = WIFEXITED(raw);
    r.status = r.exited ? WEXITSTATUS(raw) : -1;
    r.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
    r.max_rss_kib = usage.ru_maxrss;
}

}  // namespace

int ProcessResult::err_lines() const { return int(std::count(err.begin(), err.end(), '\n')); }

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          const ProcessOptions& options) {
    const CaptureFile out, err;
    ProcessResult r;
    const pid_t pid = spawn(program, args, options, out, err);
    r.started = pid > 0;
    if (!r.started) return r;
    wait_for(pid, options, r);
    r.out = out.text();
    r.err = err.text();
    return r;
}

ProcessResult run_edubpt(const std::vector<std::string>& args, const ProcessOptions& options) {
    return run_process(kEdubpt, args, options);
}

ProcessResult run_with_deadline(const std::string& program, const std::vector<std::string>& args,
                                double deadline_seconds) {
    ProcessOptions options;
    options.timeout_seconds = deadline_seconds;
    return run_process(program, args, options);
}

std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> all;
    std::istringstream in(text);
    for (std::string word; in >> word;) all.push_back(word);
    return all;
}

}  // namespace edubpt::testing
