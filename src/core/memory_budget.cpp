#include "core/memory_budget.h"

#include <cmath>
#include <cstdio>
#include <sys/resource.h>

#include "core/input_error.h"
#include "core/vec3.h"

namespace edubpt {

std::size_t render_image_bytes(int width, int height) {
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    // pass buffer + 2 films (sum, sum of squares) + mean image, in double; 32-bit output copy
    return pixels * (sizeof(Vec3) * (1 + 2 * 2 + 1) + 3 * sizeof(float));
}

std::string format_bytes(std::size_t bytes) {
    char b[32];
    const double mib = double(bytes) / (1024.0 * 1024.0);
    if (mib < 1024) std::snprintf(b, sizeof b, "%.1f MiB", mib);
    else std::snprintf(b, sizeof b, "%.1f GiB", mib / 1024);
    return b;
}

void check_thread_stacks(int threads, std::size_t bytes) {
    rlimit space{}, stack{};
    if (::getrlimit(RLIMIT_AS, &space) != 0 || space.rlim_cur == RLIM_INFINITY) return;
    constexpr std::size_t kDefaultStack = std::size_t(8) << 20, kProgram = std::size_t(64) << 20;
    const std::size_t per_thread =
        ::getrlimit(RLIMIT_STACK, &stack) == 0 && stack.rlim_cur != RLIM_INFINITY ? stack.rlim_cur : kDefaultStack;
    const std::size_t needed = std::size_t(threads) * per_thread + bytes + kProgram;
    if (needed <= space.rlim_cur) return;
    throw InputError("--threads", std::to_string(threads) + " threads with their stacks need about " +
                                      format_bytes(needed) + " of address space, more than its limit of " +
                                      format_bytes(space.rlim_cur) + " (ulimit -v): use fewer threads");
}

std::string memory_limit_problem(double gib) {
    if (gib > 0 && gib <= kMaxMemoryLimitGiB) return "";
    return "must be a number of GiB > 0 and <= " + std::to_string(int(kMaxMemoryLimitGiB));
}

void check_memory(std::size_t bytes, const std::string& what, double limit_gib) {
    const double limit = limit_gib * 1024.0 * 1024.0 * 1024.0;
    if (double(bytes) <= limit) return;
    char b[64];
    std::snprintf(b, sizeof b, "%g GiB", limit_gib);
    throw InputError("--memory-limit", what + " needs about " + format_bytes(bytes) + ", more than the limit of " +
                                           b + " (raise it with --memory-limit GIB)");
}

}  // namespace edubpt
