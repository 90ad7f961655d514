// --stats: frame times while playing and the latency of the last edit, printed at exit as
// one JSON line:
//   frame_ms_mean, frame_ms_p95   wall time of one loop iteration (events, UI, three
//                                 viewports, ImGui, swap) over the frames drawn while the
//                                 timeline played, the first drawn frame excluded;
//                                 frame_ms_idle_mean / _p95 over those of them drawn while no
//                                 load, embedding or synthesis ran (the drawing alone: on a
//                                 small machine the workers share the cores with llvmpipe)
//   edit_to_first_frame_ms        the last edit (a synthesis request) to its first frames
//                                 arriving in the Result viewport (Synthesizer)
//   edit_to_complete_ms           the last edit to its complete result
//   startup_ms                    process start (the kernel's start time of this process)
//                                 to the first frame swapped to the window
//   result_frames                 frames of the shown result
//   panel_regions_copied / _drawn the panel cache's regions copied and drawn, over all
//                                 frames (panel_cache.h); with --check-panel-cache also
//                                 panel_cache_check: frames compared with a full redraw,
//                                 those that differed, differing pixels, the largest
//                                 channel difference
// Values that never happened are null.
#pragma once

#include <string>
#include <vector>

namespace fs::gui {

class PanelCache;
class Synthesizer;

class FrameStats {
public:
    void frame(double ms, bool playing, bool background_work);
    void first_frame_drawn();   // once, after the first swap
    // `renderer` (GL_RENDERER) and `samples` (ViewSettings::samples) say what drew the frames.
    std::string json(const Synthesizer& synth, const std::string& renderer, int samples, const PanelCache& panels) const;

private:
    std::vector<double> playing_ms_, idle_ms_;
    int frames_ = 0;
    double startup_ms_ = -1;
};

// Milliseconds since this process started (from /proc/self/stat and /proc/uptime; < 0
// where they cannot be read).
double ms_since_process_start();

}  // namespace fs::gui
