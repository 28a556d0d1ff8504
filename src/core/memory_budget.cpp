#include "core/memory_budget.h"

#include <cmath>
#include <cstdio>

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
