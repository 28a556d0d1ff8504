// SIGINT and SIGTERM for the commands that render and write files. The first
// signal asks the work to stop (interrupt_flag(): the render loop stops at the
// next chunk, and a command that is writing its outputs finishes the file it is
// writing and writes no more). A second signal stops at once: the temporary file
// being written, if any, is removed, so that every output is complete or absent.
#pragma once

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

}  // namespace edubpt
