// Timeline: the shared playhead of every viewport, in seconds.
//
// Clips keep their own frame rate (canonical clips are 30 fps, raw-FK fallbacks play at
// the file's rate); each viewport maps the shared time to its clip's frame and holds the
// last frame when its clip is shorter. The frame counter and the scrubber step at
// `fps` (the highest rate among the loaded clips), so every frame of every clip can be
// reached.
#pragma once

namespace fs::gui {

struct Timeline {
    double time_s = 0.0;
    double duration_s = 0.0;   // longest loaded clip
    double fps = 30.0;
    bool playing = true;
    bool loop = true;
    float speed = 1.0f;

    void set_range(double duration, double frames_per_second);
    // Real time elapsed since the last frame; wraps or stops at the end.
    void advance(double dt_s);
    int frame() const;          // 0-based, at `fps`
    int num_frames() const;     // frames at `fps` covering the duration
    void seek_frame(int f);
    void step(int frames) { playing = false; seek_frame(frame() + frames); }
};

}  // namespace fs::gui
