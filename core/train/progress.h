// Terminal progress of a long job on stderr: a bar with percentage, ETA, samples/s and the
// current NLL. On a TTY one line redrawn with '\r' (at most ~10 times a second);
// otherwise (logs, CI) a full line every `line_every_s` seconds.
#pragma once

#include <cstdio>
#include <string>

namespace fs::train {

struct ProgressInfo {
    double fraction = 0;        // of the budget, 0..1
    double eta_s = -1;          // < 0: unknown
    long long step = 0;
    double epoch = 0;
    double samples_per_s = 0;
    double train_nll = 0;       // per dim; NaN: none yet
    double test_nll = 0;        // per dim; NaN: none yet
    long long test_step = -1;   // step of the held-out evaluation test_nll comes from; -1: none
};

class Progress {
public:
    // tty < 0: decide with isatty(stream).
    explicit Progress(std::FILE* stream = stderr, int tty = -1, double line_every_s = 10.0);
    // Draws if due (or `force`).
    void update(const ProgressInfo& info, bool force = false);
    // A message on its own line (the bar is redrawn after it).
    void message(const std::string& text);
    void finish();   // ends the bar's line

    static std::string render(const ProgressInfo& info, int bar_width);

private:
    std::FILE* out_;
    bool tty_;
    double every_;
    double last_ = -1e9;
    bool drawn_ = false;
};

std::string format_duration(double seconds);   // "1h02m", "3m07s", "12s"

}  // namespace fs::train
