// Starting build/edubpt as a child process, for the tests that drive the command
// line (Ctrl-C, mutated inputs with a time limit).
#pragma once
#include <fcntl.h>
#include <spawn.h>
#include <sys/types.h>

#include <string>
#include <vector>

extern char** environ;

namespace edubpt::testing {

inline const std::string kEdubpt = std::string(EDUBPT_BINARY_DIR) + "/edubpt";

// Start `program` with `args`, its stdout and stderr written to the files named
// (nullptr: inherited). Returns the child's pid, or -1 if it could not start.
inline pid_t start_program(const std::string& program, const std::vector<std::string>& args, const char* stdout_file,
                           const char* stderr_file) {
    std::vector<std::string> all = {program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (stdout_file) posix_spawn_file_actions_addopen(&actions, 1, stdout_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (stderr_file) posix_spawn_file_actions_addopen(&actions, 2, stderr_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
}

// The same for build/edubpt.
inline pid_t start_edubpt(const std::vector<std::string>& args, const char* stdout_file, const char* stderr_file) {
    return start_program(kEdubpt, args, stdout_file, stderr_file);
}

}  // namespace edubpt::testing
