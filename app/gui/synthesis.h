// Synthesis off the UI thread: loading a model file and running style transfer.
//
// Synthesizer is owned by the UI thread. request_model() and request() return at once;
// each runs as a BackgroundJob (background_job.h) and poll(), called once per frame,
// picks up what finished. Model loads supersede each other (Retire). A FlowModel is not
// thread-safe, so at most one transfer runs at a time (Queue): a new request while one
// runs sets the running job's cancel flag and waits (queued, not blocking) until it has
// stopped; a newer request replaces a queued one. The progress value is an atomic the UI
// reads each frame; finished chunks of frames come back as partial results
// (Event::Partial). Style encodings are kept per clip path for the loaded model, so
// moving a slider or the map over known clips does not encode them again; so are the
// models adapted to style clips (the last kAdaptCacheSize), so only a new style clip
// fine-tunes.
#pragma once

#include "app/gui/background_job.h"
#include "app/gui/clip_loader.h"
#include "core/common/error.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/style/foot_lock.h"
#include "core/style/style_adaptation.h"
#include "core/style/style_transfer.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fs::gui {

constexpr size_t kAdaptCacheSize = 8;   // adapted models kept (compact: 5 MB each; wen2021: 340 MB)

// One style clip of a transfer: its encoding is blended with the others' by weight
// (style::blend_styles; one clip of any weight is that clip). `motion` is the clip as
// loaded by the UI; null means the job reads `path` itself (the style map's neighbours).
struct StyleSource {
    std::string path;
    std::shared_ptr<const CanonicalMotion> motion;
    float weight = 1.0f;
};

// What one transfer needs; the clips and the model are shared with the UI (read-only).
struct SynthRequest {
    std::vector<StyleSource> styles;
    std::shared_ptr<const CanonicalMotion> content;
    std::shared_ptr<const Clip> content_clip;   // C as read: the export writes on its rig
    std::string style_name, content_name;       // for messages: the main style's and the content's paths
    bool zero_init = false;
    float temperature = 1.0f;   // scales the style's latents (LatentEdit::temperature)
    float strength = 1.0f;      // TransferOptions::strength
    float style_start = 1.0f;   // TransferOptions::style_start: 1 starts from the style's first poses
    style::LatentSource latents = style::LatentSource::sequence;
    uint64_t seed = 0;
    style::LatentEdit edit;     // the latent sliders' offset and scale (latent_directions.h); temperature set from above
    // Adaptation to each style clip (steps 0: off). Adapted models are cached per clip and
    // these options; blends and strength combine them in weight space (combine_adaptations).
    style::AdaptOptions adapt;
    // The posture analogy (core/style/posture_prior.h) at `strength` after synthesis, when
    // the model carries a posture prior (as flowstyle-cli transfer's --analogy auto).
    bool posture_analogy = true;
    std::chrono::steady_clock::time_point edit_time = std::chrono::steady_clock::now();   // the edit that asked (stats)
};

struct SynthOutput {
    style::StyleResult result;
    std::shared_ptr<const CanonicalMotion> content;   // the canonical export's reference skeleton
    std::shared_ptr<const Clip> content_clip;         // the export's rig (C as read)
    LoadedClip clip;                                   // what the Result viewport draws
    std::string description;                           // "<content> in the style of <style>"
    int style_latent_frames = 0;
    double style_nll_per_dim = 0;
    bool zero_init = false;
    float temperature = 1.0f;
    float strength = 1.0f;
    float style_start = 1.0f;
    int adapt_steps = 0;                               // the adaptation's steps (0: none)
    bool posture_analogy = false;                      // applied (asked for, and the model has a prior)
    bool group_analogy = false;                        // as the group analogy (the model's metric has style groups)
    double adapt_seconds = 0;                          // of which fine-tuning (0 when every clip was cached)
    int styles_blended = 1;                            // clips in the style blend
    double seconds = 0;                                // encode + synthesize, wall clock
    // Foot contacts on the result (core/style/foot_lock.h's detection, the content's
    // floor), in the result's frames: what the Compare view marks. Empty when the
    // detection failed (contacts_error says why).
    std::vector<style::FootContact> contacts;
    std::string contacts_error;
};

class Synthesizer {
public:
    // Partial: more frames of the running transfer are ready (partial()).
    enum class Event { None, ModelLoaded, ModelFailed, Partial, Synthesized, SynthFailed };

    Synthesizer();
    ~Synthesizer();
    Synthesizer(const Synthesizer&) = delete;
    Synthesizer& operator=(const Synthesizer&) = delete;

    void request_model(const std::string& path);
    void request(SynthRequest r);
    void cancel();
    // Picks up at most one finished job per call; call until it returns None.
    Event poll();

    bool has_model() const { return model_ != nullptr; }
    const std::string& model_path() const { return model_path_; }
    const flow::LoadedModel* model() const { return model_.get(); }
    bool model_loading() const { return model_job_.running(); }
    const std::string& requested_model() const { return requested_model_; }
    const std::string& model_error() const { return model_error_; }

    bool busy() const { return job_.busy(); }
    float progress() const { return job_.progress(); }
    double elapsed_s() const { return job_.elapsed_s(); }
    const SynthOutput* output() const { return output_.get(); }
    // The frames [0, n) the running transfer has finished (what the Result viewport shows
    // while it runs); null when the job has none yet or none runs.
    const LoadedClip* partial() const { return busy() ? partial_.get() : nullptr; }
    // Timing of the newest request (ms from its edit_time; < 0 until it happened).
    double edit_to_first_frame_ms() const { return first_frame_ms_; }
    double edit_to_complete_ms() const { return complete_ms_; }
    int result_frames() const { return output_ ? output_->result.motion.num_frames : 0; }
    const std::string& error() const { return error_; }
    int completed() const { return completed_; }   // transfers finished so far

    // Writes the shown result as BVH (atomic): on the content clip's own rig
    // (core/style/rig_export.h, feet planted), or, when rig_path names a BVH file (the
    // user's character), retargeted onto that file's rig (core/style/retarget.h), or with
    // `canonical` on the 21-joint canonical skeleton in the content's units and axes (at
    // its frame rate with restore_fps).
    Status export_bvh(const std::string& path, bool canonical, bool restore_fps, const std::string& rig_path = {}) const;

private:
    std::shared_ptr<flow::LoadedModel> model_;
    std::string model_path_, requested_model_, model_error_;
    BackgroundJob<flow::LoadedModel> model_job_{BackgroundJob<flow::LoadedModel>::Overlap::Retire};
    BackgroundJob<SynthOutput> job_{BackgroundJob<SynthOutput>::Overlap::Queue};
    std::unique_ptr<SynthOutput> output_;
    std::shared_ptr<const LoadedClip> partial_;
    int partial_seen_ = 0;
    std::string error_;
    int completed_ = 0;
    double first_frame_ms_ = -1, complete_ms_ = -1;
    std::chrono::steady_clock::time_point last_edit_;
    struct EncodingCache;
    struct AdaptCache;
    std::shared_ptr<EncodingCache> encodings_;   // style encodings by clip path, for this model
    std::shared_ptr<AdaptCache> adapted_;        // models adapted to style clips, for this model
    struct PartialFrames;
    std::shared_ptr<PartialFrames> partial_frames_;   // the newest request's finished frames
};

// The shipped model: assets/models/flowstyle.fsm, else the first *.fsm there (sorted);
// empty when there is none.
std::string default_model_path(const std::string& assets_dir);

}  // namespace fs::gui
