// Running one of the project's programs as a child process, for the tests of bad
// input and faults: its exit status or signal, its stderr, its peak memory (max
// RSS from wait4) and its time, killed (SIGKILL) past a deadline.
#pragma once
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/spawn.h"

namespace edubpt::testing {

struct ChildResult {
    bool started = false;
    bool exited = false;     // by exit(): `status` holds the exit status
    int status = -1;
    int signal = 0;          // the signal that ended it, if one did
    bool timed_out = false;  // killed at the deadline
    std::string err;         // what it wrote to stderr
    long max_rss_kib = 0;
    double seconds = 0;
    int lines() const {
        int n = 0;
        for (char c : err) n += c == '\n';
        return n;
    }
};

// Run `program` with `args`; stdout goes to /dev/null. `during(pid, elapsed)` is
// called every millisecond or so while it runs (to send it signals).
inline ChildResult run_child(const std::string& program, const std::vector<std::string>& args,
                             double deadline_seconds,
                             const std::function<void(pid_t, double)>& during = {}) {
    namespace fs = std::filesystem;
    static int serial = 0;
    const fs::path err_file =
        fs::temp_directory_path() / ("edubpt-child-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
    ChildResult r;
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = start_program(program, args, "/dev/null", err_file.c_str());
    r.started = pid > 0;
    if (!r.started) return r;
    int raw = 0;
    rusage usage{};
    for (;;) {
        const pid_t done = wait4(pid, &raw, WNOHANG, &usage);
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (done == pid) break;
        if (r.seconds > deadline_seconds && !r.timed_out) {
            r.timed_out = true;
            ::kill(pid, SIGKILL);
        }
        if (during && !r.timed_out) during(pid, r.seconds);
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    r.exited = WIFEXITED(raw);
    r.status = r.exited ? WEXITSTATUS(raw) : -1;
    r.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
    r.max_rss_kib = usage.ru_maxrss;
    std::ifstream in(err_file);
    std::stringstream text;
    text << in.rdbuf();
    r.err = text.str();
    fs::remove(err_file);
    return r;
}

}  // namespace edubpt::testing
