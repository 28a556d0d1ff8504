#include "core/stop_signals.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

#include "core/render_loop.h"

namespace edubpt {
namespace {

std::atomic<int> first_signal{0};
std::atomic<int> signals_seen{0};
// The temporary file being written: a fixed buffer, so that the handler reads it
// without allocating. `writing` says whether it holds a path.
char temporary_file[4096];
std::atomic<bool> writing{false};

void write_stderr(const char* text) {
    const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
    (void)ignored;
}

void on_stop_signal(int sig) {
    int expected = 0;
    first_signal.compare_exchange_strong(expected, sig);
    interrupt_flag().store(true);
    if (signals_seen.fetch_add(1) == 0) return;
    // A second signal: stop now, leaving no temporary file behind.
    if (writing.load()) ::unlink(temporary_file);
    write_stderr("\nedubpt: stopped at once by a second signal; the files written before are complete, "
                 "the one being written was removed\n");
    ::_exit(128 + first_signal.load());
}

}  // namespace

void install_stop_handlers() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return first_signal.load(); }

int exit_status_for(int signal) { return 128 + signal; }

void set_file_being_written(const char* temporary_path) {
    if (!temporary_path) {
        writing.store(false);
        return;
    }
    writing.store(false);
    std::strncpy(temporary_file, temporary_path, sizeof temporary_file - 1);
    temporary_file[sizeof temporary_file - 1] = '\0';
    writing.store(true);
}

bool may_write_next(bool signalled_before_writing) { return signalled_before_writing || stop_signal() == 0; }

OutputsWritten write_in_turn(const std::vector<Output>& outputs) {
    const bool signalled_before_writing = stop_signal() != 0;
    OutputsWritten w;
    for (const Output& o : outputs) {
        if (!may_write_next(signalled_before_writing)) {
            w.not_written.push_back(o.name);
            continue;
        }
        try {
            o.write();
            w.written.push_back(o.name);
        } catch (const std::runtime_error& e) {
            w.failed.push_back(e.what());
        }
    }
    return w;
}

bool report_outputs(const char* program, const OutputsWritten& w) {
    std::string list;
    for (const auto& name : w.not_written) list += (list.empty() ? "" : ", ") + name;
    if (!list.empty()) std::fprintf(stderr, "%s: interrupted while writing: not written: %s\n", program, list.c_str());
    for (const auto& failure : w.failed)
        std::fprintf(stderr, "%s: error: %s; the file there before, if any, is as it was\n", program, failure.c_str());
    return w.not_written.empty() && w.failed.empty();
}

}  // namespace edubpt
