// Running a program as a child process, the one way every test does it: its exit
// status or the signal that ended it, what it wrote to stdout and stderr, its peak
// memory (max RSS) and its time; optionally in another directory, with variables
// added to its environment, killed (SIGKILL) past a deadline, sent signals at given
// moments. No shell: the arguments reach the program as they are.
#pragma once
#include <sys/types.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace edubpt::testing {

// build/edubpt, the program the command-line tests run.
inline const std::string kEdubpt = std::string(EDUBPT_BINARY_DIR) + "/edubpt";
// build/edubpt-viewer-headless, the viewer without a window (absent if built with
// EDUBPT_VIEWER=OFF).
inline const std::string kViewerHeadless = std::string(EDUBPT_BINARY_DIR) + "/edubpt-viewer-headless";

struct ProcessResult {
    bool started = false;    // false: the program could not be started (no such file, not executable)
    bool exited = false;     // ended by exit(): `status` holds its exit status
    int status = -1;         // -1 unless it exited
    int signal = 0;          // the signal that ended it, if one did
    bool timed_out = false;  // killed at the deadline
    int signals_sent = 0;    // how many of ProcessOptions::signals it was sent
    std::string out, err;    // what it wrote (with merge_stderr, both are in `out`)
    long max_rss_kib = 0;
    double seconds = 0;

    int err_lines() const;  // how many lines `err` holds (its newlines)
};

// A signal sent once, `after_seconds` after the start (if the program still runs).
struct TimedSignal {
    int number;
    double after_seconds;
};

struct ProcessOptions {
    std::string cwd;                                       // "": this process's directory
    std::vector<std::pair<std::string, std::string>> env;  // set in the child's environment
    double timeout_seconds = 0;                            // 0: no deadline
    std::vector<TimedSignal> signals;
    std::function<void(double seconds)> while_running;  // called about every half millisecond
    bool merge_stderr = false;  // stderr into `out`, interleaved as written (as 2>&1)
};

// What `f` writes to this process's stderr (file descriptor 2) while it runs, through
// a temporary file (std::tmpfile).
template <class F>
std::string stderr_of(F&& f) {
    std::fflush(stderr);
    FILE* captured = std::tmpfile();
    const int saved = ::dup(2);
    ::dup2(::fileno(captured), 2);
    f();
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    std::rewind(captured);
    std::string text;
    for (int c; (c = std::fgetc(captured)) != EOF;) text += char(c);
    std::fclose(captured);
    return text;
}

// Run `program` (a path, or a name looked up in PATH) with `args`; stdin is /dev/null.
ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          const ProcessOptions& options = {});

// The same for build/edubpt.
ProcessResult run_edubpt(const std::vector<std::string>& args, const ProcessOptions& options = {});

// `program` run with `args`, killed (SIGKILL) past `deadline_seconds`.
ProcessResult run_with_deadline(const std::string& program, const std::vector<std::string>& args,
                                double deadline_seconds);

// `text` line by line.
std::vector<std::string> lines_of(const std::string& text);

// `text` split at spaces: "render scene.toml -q" -> {"render", "scene.toml", "-q"}.
std::vector<std::string> words(const std::string& text);

}  // namespace edubpt::testing
