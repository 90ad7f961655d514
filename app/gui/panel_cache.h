// PanelCache: draws ImGui's frame into the window, rasterizing again only the regions whose
// draw lists changed since the last frame; the others are copied from an offscreen copy of
// their pixels.
//
// Why: on a software rasteriser (Mesa llvmpipe on two cores, 1600x900) the side panels
// cost about 7 ms of a 16 ms frame, and while an animation plays they rarely change; a
// copy of their pixels costs a fraction of that (bench/results/gui-stats.md).
//
// How: the draw lists are grouped into regions with disjoint pixel rectangles
// (panel_regions.h). A cacheable region (no 3D viewport's callback in it) whose rectangle
// and content hash equal one the cache holds is copied with glBlitFramebuffer; every
// other region is drawn, and the cacheable ones among them are copied into the cache
// after. Regions are disjoint, so what order they are drawn and copied in does not matter.
//
// Owns an RGBA8 renderbuffer the window's size and its framebuffer. Needs a
// single-sampled window (a blit cannot write a multisampled one); otherwise, or without
// the GL objects, draw() draws every list each frame.
#pragma once

#include "app/gui/panel_regions.h"
#include "render/gl.h"

#include <cstdint>
#include <vector>

struct ImDrawData;
struct ImDrawList;

namespace fs::gui {

class PanelCache {
public:
    PanelCache() = default;
    PanelCache(const PanelCache&) = delete;
    PanelCache& operator=(const PanelCache&) = delete;
    ~PanelCache();

    // Draws `data` into framebuffer 0 (fb_width x fb_height pixels), which the caller has
    // cleared with clear_window(). Leaves framebuffer 0 bound.
    void draw(ImDrawData& data, int fb_width, int fb_height);

    struct Counters {
        long long regions_copied = 0;   // regions taken from the cache, over all frames
        long long regions_drawn = 0;    // regions rasterized (cacheable or not)
    };
    const Counters& counters() const { return counters_; }

    // Tests (--check-panel-cache): the window's pixels in this frame's cacheable regions
    // after draw() against `data` drawn in full offscreen, compared in RGB. Call after
    // draw(), before the swap. (The 3D viewports are drawn afresh either way; their depth
    // ties may fall differently in the offscreen target's depth buffer.)
    static constexpr int kBlendTolerance = 1;   // an offscreen RGBA8 target and the window round blends apart by 1
    struct Check {
        long long frames = 0;
        long long frames_differing = 0;
        long long pixels_differing = 0;   // channel difference > kBlendTolerance, over all frames
        int max_difference = 0;           // largest channel difference seen, 0..255
    };
    void check(ImDrawData& data, int fb_width, int fb_height);
    const Check& checked() const { return check_; }

private:
    bool ensure(int fb_width, int fb_height);   // the renderbuffer at the window's size; false = no cache
    void release();

    struct Held {   // a region whose pixels the renderbuffer holds
        PixelRect rect;
        uint64_t hash = 0;
    };
    int state_ = 0;   // 0 = not yet asked, 1 = usable, -1 = unusable (multisampled window)
    int width_ = 0, height_ = 0;
    GLuint fbo_ = 0, colour_ = 0;   // colour_: a renderbuffer
    std::vector<Held> held_;
    std::vector<ListFacts> facts_;      // scratch, per frame
    std::vector<ImDrawList*> to_draw_;  // scratch, per frame
    Counters counters_;
    Check check_;
};

}  // namespace fs::gui
