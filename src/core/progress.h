// A progress bar with rate and ETA on stderr. On a terminal it redraws one line;
// elsewhere (CI logs) it prints a line every 10 %.
#pragma once
#include <string>

#include "core/render_loop.h"

namespace edubpt {

class ProgressBar {
public:
    // `unit` names what the rate counts, e.g. "paths".
    ProgressBar(std::string unit, bool enabled);
    void update(const ProgressInfo& info);
    void finish();

private:
    std::string unit_;
    bool enabled_, tty_;
    double last_draw_ = -1;
    int last_decile_ = -1;
    bool drawn_ = false;
};

std::string format_duration(double seconds);
std::string format_rate(double per_second);  // 12.3 M, 456 k, ...

}  // namespace edubpt
