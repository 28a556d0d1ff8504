#include "core/stop_signals.h"

#include <atomic>
#include <csignal>
#include <cstring>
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

}  // namespace edubpt
