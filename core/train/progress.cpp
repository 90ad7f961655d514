#include "core/train/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unistd.h>

namespace fs::train {

static double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string format_duration(double s) {
    if (!(s >= 0) || !std::isfinite(s)) return "?";
    const long long t = static_cast<long long>(std::llround(s));
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t / 60) % 60);
    else if (t >= 60)
        std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%llds", t);
    return buf;
}

Progress::Progress(std::FILE* stream, int tty, double line_every_s)
    : out_(stream), tty_(tty < 0 ? ::isatty(::fileno(stream)) != 0 : tty != 0), every_(line_every_s) {}

std::string Progress::render(const ProgressInfo& p, int width) {
    const double f = std::clamp(p.fraction, 0.0, 1.0);
    char bar[132] = {0};
    width = std::clamp(width, 0, 128);
    if (width > 0) {
        const int filled = static_cast<int>(f * width);
        bar[0] = '[';
        for (int i = 0; i < width; ++i) bar[1 + i] = i < filled ? '#' : '.';
        bar[1 + width] = ']';
        bar[2 + width] = ' ';
    }
    char train[32] = "-", test[32] = "-";
    if (std::isfinite(p.train_nll)) std::snprintf(train, sizeof train, "%.4f", p.train_nll);
    if (std::isfinite(p.test_nll)) std::snprintf(test, sizeof test, "%.4f", p.test_nll);
    const std::string eta = p.eta_s >= 0 ? format_duration(p.eta_s) : "?";
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s%3.0f%% step %lld epoch %.2f  %.0f samples/s  nll/dim %s  test %s  ETA %s", bar,
                  100 * f, p.step, p.epoch, p.samples_per_s, train, test, eta.c_str());
    return buf;
}

void Progress::update(const ProgressInfo& info, bool force) {
    const double t = now_s();
    if (!force && t - last_ < (tty_ ? 0.1 : every_)) return;
    last_ = t;
    if (tty_) {
        std::fprintf(out_, "\r%s\033[K", render(info, 24).c_str());
        drawn_ = true;
    } else {
        std::fprintf(out_, "%s\n", render(info, 0).c_str());
    }
    std::fflush(out_);
}

void Progress::message(const std::string& text) {
    if (tty_ && drawn_) std::fprintf(out_, "\r\033[K");
    std::fprintf(out_, "%s\n", text.c_str());
    std::fflush(out_);
    drawn_ = false;
    last_ = -1e9;   // redraw the bar at the next update
}

void Progress::finish() {
    if (tty_ && drawn_) std::fprintf(out_, "\n");
    drawn_ = false;
    std::fflush(out_);
}

}  // namespace fs::train
