// SIGINT and SIGTERM for the commands that render and write files. The first
// signal asks the work to stop (interrupt_flag(): the render loop stops at the
// next chunk, and a command that is writing its outputs finishes the file it is
// writing and writes no more). A second signal stops at once: the temporary file
// being written, if any, is removed, so that every output is complete or absent.
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace edubpt {

// Install the handlers; until the command ends.
void install_stop_handlers();
// 0 while no signal came, else the first one's number.
int stop_signal();
// 128 + the signal's number: 130 for SIGINT, 143 for SIGTERM.
int exit_status_for(int signal);
// What write_image() and write_text_file() tell the handler: the temporary file
// they are writing (nullptr: none). The path is copied; async-signal-safe to read.
void set_file_being_written(const char* temporary_path);

// The outputs of a command, written in turn as every command writes them: a signal
// that came before the writing began lets them all be written (the work so far is
// saved); one that comes during the writing lets the file being written finish
// and the rest are not written. A file that cannot be written (a full disk) is
// said, the file there before is left as it was, and the next ones are tried.
// Whether the next file may be begun: `signalled_before_writing` is whether a signal
// had come when the writing began (stop_signal() != 0 then).
bool may_write_next(bool signalled_before_writing);
struct Output {
    std::string name;             // as the messages name it: its path
    std::function<void()> write;  // throws std::runtime_error when it cannot write
};
struct OutputsWritten {
    std::vector<std::string> written, not_written, failed;  // failed: each one's message
};
OutputsWritten write_in_turn(const std::vector<Output>& outputs);
// Says on stderr, after "PROGRAM: ", what was not written and why; true when every
// output was written (or none was asked for).
bool report_outputs(const char* program, const OutputsWritten& w);

}  // namespace edubpt
