#include "core/progress.h"

#include <cstdio>
#include <unistd.h>

namespace edubpt {

ProgressBar::ProgressBar(std::string unit, bool enabled)
    : unit_(std::move(unit)), enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}

std::string format_duration(double s) {
    char buf[32];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
    return buf;
}

std::string format_rate(double r) {
    char buf[32];
    if (r >= 1e9) std::snprintf(buf, sizeof buf, "%.2f G", r / 1e9);
    else if (r >= 1e6) std::snprintf(buf, sizeof buf, "%.2f M", r / 1e6);
    else if (r >= 1e3) std::snprintf(buf, sizeof buf, "%.1f k", r / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f ", r);
    return buf;
}

void ProgressBar::update(const ProgressInfo& p) {
    if (!enabled_) return;
    const double fraction = p.passes_total > 0 ? double(p.passes_done) / double(p.passes_total)
                                               : std::min(1.0, p.elapsed_seconds / p.time_budget);
    const int decile = static_cast<int>(fraction * 10);
    if (tty_ ? (p.elapsed_seconds - last_draw_ < 0.1 && fraction < 1) : decile == last_decile_) return;
    last_draw_ = p.elapsed_seconds;
    last_decile_ = decile;
    const double rate = p.elapsed_seconds > 0 ? double(p.samples) / p.elapsed_seconds : 0;
    const double eta = fraction > 0 ? p.elapsed_seconds * (1 - fraction) / fraction : 0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '=');
    bar.resize(kWidth, ' ');
    std::fprintf(stderr, "%s[%s] %3.0f%%  %lld spp  %s%s/s  elapsed %s  ETA %s%s",
                 tty_ ? "\r" : "", bar.c_str(), 100 * fraction, static_cast<long long>(p.passes_done),
                 format_rate(rate).c_str(), unit_.c_str(), format_duration(p.elapsed_seconds).c_str(),
                 format_duration(eta).c_str(), tty_ ? "   " : "\n");
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::finish() {
    if (enabled_ && tty_ && drawn_) std::fputc('\n', stderr);
}

}  // namespace edubpt
