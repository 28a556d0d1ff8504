// The largest allocations of a command, estimated before they are made and refused
// above a limit (--memory-limit GIB), instead of failing with std::bad_alloc
// half-way through, or taking the machine's memory.
#pragma once
#include <cstddef>
#include <string>

namespace edubpt {

constexpr double kDefaultMemoryLimitGiB = 4.0;
constexpr double kMaxMemoryLimitGiB = 1024.0;

// The bytes an image of width x height costs for one render: the pass buffer, the
// film's two sums (and a second film when a renderer merges them), the mean image,
// and the 32-bit copy an output format is written from.
std::size_t render_image_bytes(int width, int height);

// Throws InputError("--memory-limit", ...) when `bytes` (what `what` needs) is more
// than `limit_gib` GiB, saying both figures and how to raise the limit.
void check_memory(std::size_t bytes, const std::string& what, double limit_gib);

// Throws InputError("--threads", ...) when `threads` threads' stacks (each of the
// size RLIMIT_STACK gives them) and `bytes` would pass the process's address-space
// limit (ulimit -v), where the thread library would fail half-way instead.
void check_thread_stacks(int threads, std::size_t bytes);

// "" if 0 < gib <= kMaxMemoryLimitGiB (a limit one may ask for), else what is wrong.
std::string memory_limit_problem(double gib);

std::string format_bytes(std::size_t bytes);  // "335.0 MiB", "19.3 GiB"

}  // namespace edubpt
