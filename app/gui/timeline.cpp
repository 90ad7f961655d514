#include "app/gui/timeline.h"

#include <algorithm>
#include <cmath>

namespace fs::gui {

void Timeline::set_range(double duration, double frames_per_second) {
    duration_s = std::max(duration, 0.0);
    fps = frames_per_second > 0.0 ? frames_per_second : 30.0;
    time_s = std::clamp(time_s, 0.0, duration_s);
}

void Timeline::advance(double dt_s) {
    if (!playing || duration_s <= 0.0) return;
    time_s += dt_s * speed;
    if (time_s > duration_s) {
        if (loop) {
            // Period includes the last frame's own duration so the loop does not stutter.
            const double period = duration_s + 1.0 / fps;
            time_s = std::fmod(time_s, period);
            if (time_s > duration_s) time_s = duration_s;
        } else {
            time_s = duration_s;
            playing = false;
        }
    }
}

int Timeline::frame() const { return static_cast<int>(std::floor(time_s * fps + 1e-6)); }

int Timeline::num_frames() const { return static_cast<int>(std::floor(duration_s * fps + 1e-6)) + 1; }

void Timeline::seek_frame(int f) {
    const int n = num_frames();
    if (loop && n > 0) f = ((f % n) + n) % n;
    f = std::clamp(f, 0, std::max(n - 1, 0));
    time_s = std::min(f / fps, duration_s);
}

}  // namespace fs::gui
