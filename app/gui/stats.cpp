#include "app/gui/stats.h"

#include "app/gui/panel_cache.h"
#include "app/gui/synthesis.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

namespace fs::gui {

double ms_since_process_start() {
    std::ifstream stat("/proc/self/stat"), up("/proc/uptime");
    std::string s;
    double uptime = 0;
    if (!std::getline(stat, s) || !(up >> uptime)) return -1;
    // Field 22 (starttime, clock ticks since boot) counts from after the command name,
    // which is in parentheses and may hold spaces.
    const size_t close = s.rfind(')');
    if (close == std::string::npos) return -1;
    std::istringstream rest(s.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 22 && rest >> field; ++i)
        if (i == 22) return (uptime - std::stod(field) / static_cast<double>(sysconf(_SC_CLK_TCK))) * 1000.0;
    return -1;
}

void FrameStats::frame(double ms, bool playing, bool background_work) {
    if (frames_++ == 0 || !playing) return;
    playing_ms_.push_back(ms);
    if (!background_work) idle_ms_.push_back(ms);
}

void FrameStats::first_frame_drawn() {
    if (startup_ms_ < 0) startup_ms_ = ms_since_process_start();
}

std::string FrameStats::json(const Synthesizer& synth, const std::string& renderer, int samples, const PanelCache& panels) const {
    nlohmann::json j;
    auto or_null = [](double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
    auto summarise = [&](std::vector<double> v, const char* mean, const char* p95) {
        if (v.empty()) {
            j[mean] = nullptr;
            j[p95] = nullptr;
            return;
        }
        std::sort(v.begin(), v.end());
        j[mean] = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
        j[p95] = v[std::min(v.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(v.size())))];
    };
    summarise(playing_ms_, "frame_ms_mean", "frame_ms_p95");
    summarise(idle_ms_, "frame_ms_idle_mean", "frame_ms_idle_p95");
    j["frames_idle"] = idle_ms_.size();
    j["frames_playing"] = playing_ms_.size();
    j["edit_to_first_frame_ms"] = or_null(synth.edit_to_first_frame_ms());
    j["edit_to_complete_ms"] = or_null(synth.edit_to_complete_ms());
    j["startup_ms"] = or_null(startup_ms_);
    j["result_frames"] = synth.result_frames();
    j["renderer"] = renderer;
    j["samples"] = samples;
    j["panel_regions_copied"] = panels.counters().regions_copied;
    j["panel_regions_drawn"] = panels.counters().regions_drawn;
    if (const PanelCache::Check& c = panels.checked(); c.frames > 0)
        j["panel_cache_check"] = {{"frames", c.frames}, {"frames_differing", c.frames_differing},
                                  {"pixels_differing", c.pixels_differing}, {"max_difference", c.max_difference}};
    return j.dump();
}

}  // namespace fs::gui
