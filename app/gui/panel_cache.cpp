#include "app/gui/panel_cache.h"

#include "app/gui/viewport.h"
#include "render/capture.h"
#include "render/render_target.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string_view>

namespace fs::gui {

namespace {

uint64_t hash_bytes(const void* p, size_t n) {
    return std::hash<std::string_view>{}(std::string_view(static_cast<const char*>(p), n));
}

// The list's vertices, indices and commands (field by field: ImDrawCmd has padding).
uint64_t hash_list(const ImDrawList& l) {
    uint64_t h = hash_bytes(l.VtxBuffer.Data, static_cast<size_t>(l.VtxBuffer.Size) * sizeof(ImDrawVert));
    h = h * 31 + hash_bytes(l.IdxBuffer.Data, static_cast<size_t>(l.IdxBuffer.Size) * sizeof(ImDrawIdx));
    for (const ImDrawCmd& c : l.CmdBuffer) {
        const float clip[4] = {c.ClipRect.x, c.ClipRect.y, c.ClipRect.z, c.ClipRect.w};
        const uint64_t fields[4] = {reinterpret_cast<uintptr_t>(c.TextureId), c.VtxOffset, c.IdxOffset, c.ElemCount};
        h = h * 31 + hash_bytes(clip, sizeof(clip));
        h = h * 31 + hash_bytes(fields, sizeof(fields));
    }
    return h;
}

// The pixels the list can change, in GL's bottom-left framebuffer pixels. A triangle
// covers the pixels whose centres it contains, so per command: the pixels whose centres
// lie inside the bounding box of its vertices, within its clip rectangle (display coordinates,
// top-left origin). Not the clip rectangles alone: ImGui draws a window's decorations
// clipped to the whole display. A callback may fill the pixels whose centres lie in its
// clip rectangle (the viewports' scissor rounds it so: viewport.cpp). Windows placed at
// fractional coordinates then share no pixel row.
ListFacts list_facts(const ImDrawList& l, const ImDrawData& d, int fb_w, int fb_h) {
    ListFacts f;
    const float sx = d.FramebufferScale.x, sy = d.FramebufferScale.y;
    for (const ImDrawCmd& c : l.CmdBuffer) {
        if (c.UserCallback) f.callback = true;
        else if (c.ElemCount == 0) continue;
        // Framebuffer pixel coordinates, y still down.
        float x0 = (c.ClipRect.x - d.DisplayPos.x) * sx, x1 = (c.ClipRect.z - d.DisplayPos.x) * sx;
        float y0 = (c.ClipRect.y - d.DisplayPos.y) * sy, y1 = (c.ClipRect.w - d.DisplayPos.y) * sy;
        if (!c.UserCallback) {
            float vx0 = INFINITY, vy0 = INFINITY, vx1 = -INFINITY, vy1 = -INFINITY;
            for (unsigned e = 0; e < c.ElemCount; ++e) {
                const ImVec2 p = l.VtxBuffer[static_cast<int>(c.VtxOffset + l.IdxBuffer[static_cast<int>(c.IdxOffset + e)])].pos;
                vx0 = std::min(vx0, p.x);
                vy0 = std::min(vy0, p.y);
                vx1 = std::max(vx1, p.x);
                vy1 = std::max(vy1, p.y);
            }
            x0 = std::max(x0, (vx0 - d.DisplayPos.x) * sx);
            x1 = std::min(x1, (vx1 - d.DisplayPos.x) * sx);
            y0 = std::max(y0, (vy0 - d.DisplayPos.y) * sy);
            y1 = std::min(y1, (vy1 - d.DisplayPos.y) * sy);
        }
        // Pixel i's centre is i + 0.5: the pixels with lo < i + 0.5 < hi. A centre exactly on
        // the box's edge is left out: there ImGui's shapes have the transparent outer edge
        // of their anti-aliasing fringe (a filled rectangle's fringe reaches half a pixel
        // past it), and windows that meet on a pixel boundary would otherwise share a row.
        const int px0 = static_cast<int>(std::floor(x0 - 0.5f)) + 1, px1 = static_cast<int>(std::ceil(x1 - 0.5f));
        const int py0 = static_cast<int>(std::floor(y0 - 0.5f)) + 1, py1 = static_cast<int>(std::ceil(y1 - 0.5f));
        PixelRect r;
        r.x0 = std::max(0, px0);
        r.x1 = std::min(fb_w, px1);
        r.y0 = std::max(0, fb_h - py1);   // to GL's bottom-left origin
        r.y1 = std::min(fb_h, fb_h - py0);
        f.rect.add(r);
    }
    f.hash = hash_list(l);
    return f;
}

void blit(GLuint from, GLuint to, const PixelRect& r) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    if (from == 0) glReadBuffer(GL_BACK);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

// `data` with only the given lists (ImGui's backend draws whatever the ImDrawData holds).
ImDrawData subset(const ImDrawData& data, std::vector<ImDrawList*>& lists) {
    ImDrawData d = data;
    d.CmdLists = lists.data();
    d.CmdListsCount = static_cast<int>(lists.size());
    d.TotalVtxCount = d.TotalIdxCount = 0;
    for (const ImDrawList* l : lists) {
        d.TotalVtxCount += l->VtxBuffer.Size;
        d.TotalIdxCount += l->IdxBuffer.Size;
    }
    return d;
}

}  // namespace

PanelCache::~PanelCache() { release(); }

void PanelCache::release() {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (colour_) glDeleteRenderbuffers(1, &colour_);
    fbo_ = colour_ = 0;
    width_ = height_ = 0;
    held_.clear();
}

bool PanelCache::ensure(int w, int h) {
    if (state_ == 0) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        GLint samples = 0;
        glGetIntegerv(GL_SAMPLES, &samples);
        state_ = samples > 0 ? -1 : 1;
    }
    if (state_ < 0 || w <= 0 || h <= 0) return false;
    if (w == width_ && h == height_ && fbo_) return true;
    release();
    glGenRenderbuffers(1, &colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (!complete) {
        release();
        state_ = -1;
        return false;
    }
    width_ = w;
    height_ = h;
    return true;
}

void PanelCache::draw(ImDrawData& data, int fb_w, int fb_h) {
    if (!ensure(fb_w, fb_h)) {
        ImGui_ImplOpenGL3_RenderDrawData(&data);
        return;
    }
    facts_.clear();
    for (int i = 0; i < data.CmdListsCount; ++i) facts_.push_back(list_facts(*data.CmdLists[i], data, fb_w, fb_h));
    const std::vector<Region> regions = group_regions(facts_);

    auto held = [&](const Region& r) {
        return r.cacheable && std::any_of(held_.begin(), held_.end(), [&](const Held& h) { return h.rect == r.rect && h.hash == r.hash; });
    };
    std::vector<bool> copy(regions.size());
    std::vector<bool> skip(static_cast<size_t>(data.CmdListsCount));
    for (size_t k = 0; k < regions.size(); ++k) {
        copy[k] = held(regions[k]);
        ++(copy[k] ? counters_.regions_copied : counters_.regions_drawn);
        if (copy[k])
            for (int i : regions[k].lists) skip[static_cast<size_t>(i)] = true;
    }
    to_draw_.clear();
    for (int i = 0; i < data.CmdListsCount; ++i)
        if (!skip[static_cast<size_t>(i)]) to_draw_.push_back(data.CmdLists[i]);
    ImDrawData drawn = subset(data, to_draw_);
    ImGui_ImplOpenGL3_RenderDrawData(&drawn);

    // The backend restores the scissor test it found; a blit obeys it, so it goes off here.
    glDisable(GL_SCISSOR_TEST);
    std::vector<Held> now;
    for (size_t k = 0; k < regions.size(); ++k) {
        const Region& r = regions[k];
        if (copy[k]) blit(fbo_, 0, r.rect);
        else if (r.cacheable) blit(0, fbo_, r.rect);
        if (r.cacheable) now.push_back(Held{r.rect, r.hash});
    }
    held_ = std::move(now);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void PanelCache::check(ImDrawData& data, int fb_w, int fb_h) {
    const render::Image window = render::read_framebuffer(0, fb_w, fb_h);
    render::RenderTarget full;
    if (!full.ensure(fb_w, fb_h, 1)) return;
    full.bind();
    clear_window();
    ImGui_ImplOpenGL3_RenderDrawData(&data);
    const render::Image truth = render::read_framebuffer(full.resolved_framebuffer(), fb_w, fb_h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    if (window.rgba.size() != truth.rgba.size()) return;
    ++check_.frames;
    long long differing = 0;
    for (const Held& h : held_) {
        for (int y = h.rect.y0; y < h.rect.y1; ++y) {
            const int row = fb_h - 1 - y;   // Image rows are top first
            for (int x = h.rect.x0; x < h.rect.x1; ++x) {
                const size_t p = (static_cast<size_t>(row) * static_cast<size_t>(fb_w) + static_cast<size_t>(x)) * 4;
                int d = 0;
                for (size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(window.rgba[p + c]) - int(truth.rgba[p + c])));
                if (d > kBlendTolerance) ++differing;
                check_.max_difference = std::max(check_.max_difference, d);
            }
        }
    }
    check_.pixels_differing += differing;
    if (differing > 0) ++check_.frames_differing;
}

}  // namespace fs::gui
