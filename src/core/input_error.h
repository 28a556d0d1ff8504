// Problems the user can fix, found before any work: one line, exit status 2.
// Flags read "--flag: message"; files "file:line: field: message" (SceneError).
// An std::invalid_argument, so that every command's handler for bad input takes it.
#pragma once
#include <stdexcept>
#include <string>

namespace edubpt {

constexpr int kExitBadInput = 2;

struct InputError : std::invalid_argument {
    // `flag` names what is wrong ("--spp", "-o out.png", "--reference ref.exr").
    InputError(const std::string& flag, const std::string& message)
        : std::invalid_argument(flag + ": " + message), message_(message) {}
    // The message without the flag's name.
    const std::string& message() const { return message_; }

private:
    std::string message_;
};

}  // namespace edubpt
