#include "app/gui/synthesis.h"

#include "core/style/canonical_export.h"
#include "core/style/posture_prior.h"
#include "core/motion/bvh.h"
#include "core/style/retarget.h"
#include "core/style/rig_export.h"
#include "core/style/style_metric.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace fs::gui {

// Encodings by clip path; shared by the transfers of one model (one transfer runs at a
// time, the mutex only guards against one finishing while the next starts).
struct Synthesizer::EncodingCache {
    std::mutex mutex;
    std::map<std::string, std::shared_ptr<const style::StyleEncoding>> by_path;
};

// Models adapted to style clips, by clip path and adaptation options, oldest first (at
// most kAdaptCacheSize). Transfers run one at a time; the mutex guards as above.
struct Synthesizer::AdaptCache {
    std::mutex mutex;
    std::vector<std::pair<std::string, std::shared_ptr<const flow::FlowModel>>> entries;
};

// The frames a running transfer has finished so far, written by its thread per chunk and
// read by the UI thread's poll(); one per request, so a superseded transfer's chunks
// never reach the newer request's view.
struct Synthesizer::PartialFrames {
    std::mutex mutex;
    std::shared_ptr<const LoadedClip> clip;   // guarded by mutex
    int count = 0;                            // guarded by mutex
};

namespace {

// The clip's canonical motion: the UI's, else read from its file (the style map's
// neighbours).
Result<std::shared_ptr<const CanonicalMotion>> motion_of(const StyleSource& src) {
    if (src.motion) return src.motion;
    auto clip = load_clip(src.path);
    if (!clip) return clip.error();
    if (!clip->motion) return file_error(src.path, "does not map to the canonical skeleton: " + clip->canonical_error);
    return std::shared_ptr<const CanonicalMotion>(clip->motion);
}

// The clip's encoding: from the cache, else encoded (reading the file when the UI has not
// loaded it).
template <class Cache>
Result<std::shared_ptr<const style::StyleEncoding>> encoding_of(const StyleSource& src, const flow::LoadedModel& model,
                                                                Cache& cache) {
    {
        std::lock_guard<std::mutex> lock(cache.mutex);
        if (auto it = cache.by_path.find(src.path); it != cache.by_path.end()) return it->second;
    }
    auto motion = motion_of(src);
    if (!motion) return motion.error();
    auto enc = style::encode_style(model.model, model.stats, **motion);
    if (!enc) return file_error(src.path, enc.error().message);
    auto shared = std::make_shared<const style::StyleEncoding>(std::move(enc).value());
    std::lock_guard<std::mutex> lock(cache.mutex);
    cache.by_path[src.path] = shared;
    return shared;
}

std::string adapt_key(const std::string& path, const style::AdaptOptions& a) {
    return path + "|" + std::to_string(a.steps) + "|" + std::to_string(a.batch) + "|" + std::to_string(a.lr) + "|" +
           std::to_string(static_cast<int>(a.tensors)) + "|" + std::to_string(a.mirror) + "|" + std::to_string(a.rank) + "|" + std::to_string(a.neutral_reference) + "|" + std::to_string(a.seed);
}

// The model adapted to the clip: from the cache, else fine-tuned (progress and cancel
// through `control`); `adapt_s` gains the time spent fine-tuning.
template <class Cache>
Result<std::shared_ptr<const flow::FlowModel>> adapted_to(const StyleSource& src, const flow::LoadedModel& model,
                                                          const style::AdaptOptions& options, Cache& cache, JobControl& control,
                                                          double& adapt_s) {
    const std::string key = adapt_key(src.path, options);
    {
        std::lock_guard<std::mutex> lock(cache.mutex);
        for (const auto& [k, m] : cache.entries)
            if (k == key) return m;
    }
    auto motion = motion_of(src);
    if (!motion) return motion.error();
    const auto t0 = std::chrono::steady_clock::now();
    style::AdaptOptions o = options;
    o.progress = &control.progress;
    o.cancel = &control.cancel;
    auto m = style::adapt_to_style(model.model, model.stats, **motion, o);
    adapt_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!m) return m.error().cancelled() ? m.error() : file_error(src.path, "adapting the model: " + m.error().message);
    auto shared = std::make_shared<const flow::FlowModel>(std::move(m).value());
    std::lock_guard<std::mutex> lock(cache.mutex);
    cache.entries.emplace_back(key, shared);
    if (cache.entries.size() > kAdaptCacheSize) cache.entries.erase(cache.entries.begin());
    return shared;
}

// What the Result viewport draws for `motion` (the whole result or its first frames).
LoadedClip result_clip(const SynthRequest& request, const CanonicalMotion& motion) {
    LoadedClip c;
    c.path = request.content_name;
    const std::string style_name = std::filesystem::path(request.style_name).stem().string();
    // Short: the viewport overlay has one line for it.
    c.name = request.styles.size() > 1 ? "as a blend of " + std::to_string(request.styles.size()) + " styles" : "as " + style_name;
    c.source_frames = motion.num_frames;
    c.source_fps = motion.fps;
    c.source_joints = kCanonicalJoints;
    c.mapping = request.content->mapping;
    c.units = request.content->units;
    c.canonical = true;
    c.display = display_from_canonical(motion);
    return c;
}

// One transfer: encode (or look up) and blend the styles, synthesize the content chunk by
// chunk (each finished chunk into `partial`), detect the result's contacts.
template <class Cache, class Adapted, class Partial>
Result<SynthOutput> run_transfer(const SynthRequest& request, const flow::LoadedModel& model, Cache& encodings,
                                 Adapted& adapted_cache, Partial& partial, JobControl& control) {
    const auto t0 = std::chrono::steady_clock::now();
    // With adaptation: each style clip's adapted model (cached), combined by weight and
    // strength into this request's own copy, which encodes the styles and synthesizes. One
    // clip at strength 1 is its cached model itself (no copy: wen2021's is 340 MB).
    std::optional<flow::FlowModel> combined;
    std::shared_ptr<const flow::FlowModel> adapted;
    double adapt_s = 0;
    if (request.adapt.active()) {
        std::vector<std::shared_ptr<const flow::FlowModel>> per_clip;
        std::vector<const flow::FlowModel*> models;
        std::vector<float> weights;
        for (const StyleSource& src : request.styles) {
            if (control.cancel.load(std::memory_order_relaxed)) return cancelled_error();
            auto m = adapted_to(src, model, request.adapt, adapted_cache, control, adapt_s);
            if (!m) return m.error();
            per_clip.push_back(*m);
            models.push_back(per_clip.back().get());
            weights.push_back(src.weight);
        }
        if (per_clip.size() == 1 && request.strength == 1.0f) {
            adapted = per_clip[0];
        } else {
            auto copy = model.model.clone();
            if (!copy) return copy.error();
            combined = std::move(copy).value();
            if (Status st = style::combine_adaptations(model.model, models, weights, request.strength, *combined); !st)
                return file_error(request.style_name, st.error().message);
        }
    }
    const flow::FlowModel& synthesis_model = adapted ? *adapted : combined ? *combined : model.model;
    std::vector<style::StyleEncoding> encs;
    std::vector<float> weights;
    std::vector<std::shared_ptr<const CanonicalMotion>> style_motions;   // resolved once (a map neighbour is read from its file)
    for (const StyleSource& src : request.styles) {
        if (control.cancel.load(std::memory_order_relaxed)) return cancelled_error();
        if (request.adapt.active()) {   // under this request's model: not cached
            auto motion = motion_of(src);
            if (!motion) return motion.error();
            style_motions.push_back(*motion);
            auto enc = style::encode_style(synthesis_model, model.stats, **motion);
            if (!enc) return file_error(src.path, enc.error().message);
            encs.push_back(std::move(enc).value());
        } else {
            auto enc = encoding_of(src, model, encodings);
            if (!enc) return enc.error();
            encs.push_back(**enc);
        }
        weights.push_back(src.weight);
    }
    if (encs.empty()) return make_error("synthesis needs at least one style clip");
    auto blended = encs.size() == 1 ? Result<style::StyleEncoding>(std::move(encs[0])) : style::blend_styles(encs, weights);
    if (!blended) return file_error(request.style_name, blended.error().message);
    style::TransferOptions opt;
    opt.zero_init = request.zero_init;
    opt.edit = request.edit;
    opt.edit.temperature = request.temperature;
    opt.strength = request.strength;
    opt.style_start = request.style_start;
    opt.latents = request.latents;
    opt.seed = request.seed;
    // C's own latents, when the mode or strength uses them: from the cache after the
    // first such edit (a strength drag re-synthesizes, it need not re-encode C).
    std::shared_ptr<const style::StyleEncoding> content_enc;
    if (style::needs_content_latents(opt)) {
        auto enc = encoding_of(StyleSource{request.content_name, request.content, 1.0f}, model, encodings);
        if (!enc) return enc.error();
        content_enc = *enc;
        opt.content_encoding = content_enc.get();
    }
    opt.progress = &control.progress;
    opt.cancel = &control.cancel;
    opt.chunk_frames = 8;   // small chunks: the first frames show within a few ms
    opt.on_frames = [&request, &partial](const CanonicalMotion& m) {
        auto clip = std::make_shared<const LoadedClip>(result_clip(request, m));
        std::lock_guard<std::mutex> lock(partial.mutex);
        partial.clip = std::move(clip);
        ++partial.count;
    };
    auto r = style::synthesize_content(synthesis_model, model.stats, *blended, *request.content, opt);
    if (!r) return r.error().cancelled() ? r.error() : file_error(request.content_name, r.error().message);
    SynthOutput out;
    out.result = std::move(r).value();
    // The posture analogy on the whole result (the partial frames shown while synthesizing
    // are the flow's alone).
    out.posture_analogy = request.posture_analogy && !model.posture_prior.empty();
    if (out.posture_analogy) {
        for (size_t i = style_motions.size(); i < request.styles.size(); ++i) {
            auto motion = motion_of(request.styles[i]);
            if (!motion) return motion.error();
            style_motions.push_back(*motion);
        }
        std::vector<const CanonicalMotion*> styles;
        for (const auto& m : style_motions) styles.push_back(m.get());
        // The group analogy where the model's metric has style groups (transfer's default).
        std::optional<style::AnalogyGroups> groups;
        if (model.style_metric.has_groups()) {
            auto g = style::analogy_groups(model.model, model.stats, model.style_metric, *request.content, styles);
            if (!g) return file_error(request.content_name, g.error().message);
            groups = std::move(g).value();
        }
        out.group_analogy = groups.has_value();
        auto moved = style::posture_analogy(out.result.motion, styles, weights, model.posture_prior, request.strength,
                                            groups ? &*groups : nullptr);
        if (!moved) return file_error(request.content_name, moved.error().message);
        out.result.motion = std::move(moved).value();
    }
    out.content = request.content;
    out.content_clip = request.content_clip;
    out.style_latent_frames = blended->frames;
    out.style_nll_per_dim = blended->nll_per_dim;
    out.zero_init = request.zero_init;
    out.temperature = request.temperature;
    out.strength = request.strength;
    out.style_start = request.style_start;
    out.adapt_steps = request.adapt.steps;
    out.adapt_seconds = adapt_s;
    out.styles_blended = static_cast<int>(request.styles.size());
    const std::string content = std::filesystem::path(request.content_name).stem().string();
    const std::string style_name = std::filesystem::path(request.style_name).stem().string();
    out.description = content + " in the style of " +
                      (request.styles.size() > 1 ? "a blend of " + std::to_string(request.styles.size()) + " clips" : style_name);
    out.clip = result_clip(request, out.result.motion);
    // The contacts the export plants (the same detection, on the content's floor).
    auto floor = style::foot_floor(*request.content);
    auto locked = floor ? style::lock_feet(out.result.motion, *floor) : Result<style::FootLockResult>(floor.error());
    if (locked)
        out.contacts = std::move(locked->contacts);
    else
        out.contacts_error = locked.error().str();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.clip.load_seconds = out.seconds;
    return out;
}

}  // namespace

Synthesizer::Synthesizer() : encodings_(std::make_shared<EncodingCache>()), adapted_(std::make_shared<AdaptCache>()) {}
Synthesizer::~Synthesizer() = default;   // jobs cancel and join in their destructors

void Synthesizer::request_model(const std::string& path) {
    requested_model_ = path;
    model_error_.clear();
    // A load in flight is superseded: it finishes on its own and is dropped.
    model_job_.start([path](JobControl&) { return flow::load_model(path); }, path);
}

void Synthesizer::request(SynthRequest r) {
    error_.clear();
    first_frame_ms_ = complete_ms_ = -1;
    last_edit_ = r.edit_time;
    if (!model_) {
        error_ = "no model loaded";
        return;
    }
    if (r.styles.empty() || !r.content) {
        error_ = "synthesis needs a style and a content clip that map to the canonical skeleton";
        return;
    }
    // Queued behind a running transfer, which is cancelled; the newest request wins.
    partial_frames_ = std::make_shared<PartialFrames>();
    partial_.reset();
    partial_seen_ = 0;
    std::string label = r.content_name;
    job_.start([r = std::move(r), model = model_, encodings = encodings_, adapted = adapted_, partial = partial_frames_](JobControl& control) {
        return run_transfer(r, *model, *encodings, *adapted, *partial, control);
    }, std::move(label));
}

void Synthesizer::cancel() { job_.cancel(); }

Synthesizer::Event Synthesizer::poll() {
    if (std::optional<Result<flow::LoadedModel>> r = model_job_.poll()) {
        if (!*r) {
            model_error_ = r->error().str();
            return Event::ModelFailed;
        }
        model_ = std::make_shared<flow::LoadedModel>(std::move(*r).value());
        model_path_ = requested_model_;
        encodings_ = std::make_shared<EncodingCache>();   // the old model's latents mean nothing to this one
        adapted_ = std::make_shared<AdaptCache>();         // nor its adapted copies
        return Event::ModelLoaded;
    }
    auto since_edit_ms = [this] {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - last_edit_).count();
    };
    if (std::optional<Result<SynthOutput>> r = job_.poll()) {
        partial_.reset();
        if (!*r) {
            error_ = r->error().str();
            return Event::SynthFailed;
        }
        output_ = std::make_unique<SynthOutput>(std::move(*r).value());
        ++completed_;
        complete_ms_ = since_edit_ms();
        if (first_frame_ms_ < 0) first_frame_ms_ = complete_ms_;
        return Event::Synthesized;
    }
    if (job_.busy() && partial_frames_) {
        std::lock_guard<std::mutex> lock(partial_frames_->mutex);
        if (partial_frames_->count != partial_seen_) {
            partial_seen_ = partial_frames_->count;
            partial_ = partial_frames_->clip;
            if (first_frame_ms_ < 0) first_frame_ms_ = since_edit_ms();
            return Event::Partial;
        }
    }
    return Event::None;
}

Status Synthesizer::export_bvh(const std::string& path, bool canonical, bool restore_fps, const std::string& rig_path) const {
    if (!output_) return file_error(path, "nothing to export: no synthesized result yet");
    if (!canonical) {
        if (!output_->content_clip) return file_error(path, "the content clip's rig is not known: export on the canonical skeleton");
        if (rig_path.empty()) return style::write_rig_bvh(path, output_->result.motion, *output_->content_clip);
        auto rig = read_bvh(rig_path);
        if (!rig) return rig.error();
        auto clip = style::export_transfer_onto(output_->result.motion, *output_->content_clip, *rig);
        if (!clip) return clip.error();
        if (Status st = write_bvh(path, clip->skeleton, clip->motion); !st) return in_file(st.error(), path);
        return ok_status();
    }
    return style::write_canonical_bvh(path, output_->result.motion, *output_->content,
                                      style::export_options_for(*output_->content, restore_fps));
}

std::string default_model_path(const std::string& assets_dir) {
    namespace stdfs = std::filesystem;
    std::error_code ec;
    const stdfs::path dir = stdfs::path(assets_dir) / "models";
    if (stdfs::exists(dir / "flowstyle.fsm", ec)) return (dir / "flowstyle.fsm").string();
    std::vector<std::string> found;
    for (stdfs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().extension() == ".fsm" && it->is_regular_file(ec)) found.push_back(it->path().string());
    std::sort(found.begin(), found.end());
    return found.empty() ? std::string() : found.front();
}

}  // namespace fs::gui
