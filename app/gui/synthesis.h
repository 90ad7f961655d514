// Synthesis off the UI thread: loading a model file and running style transfer.
//
// Synthesizer is owned by the UI thread. request_model() and request() return at once;
// each runs as a BackgroundJob (background_job.h) and poll(), called once per frame,
// picks up what finished. Model loads supersede each other (Retire). A FlowModel is not
// thread-safe, so at most one transfer runs at a time (Queue): a new request while one
// runs sets the running job's cancel flag and waits (queued, not blocking) until it has
// stopped. The progress value is an atomic the UI reads each frame.
#pragma once

#include "app/gui/background_job.h"
#include "app/gui/clip_loader.h"
#include "core/common/error.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/style/foot_lock.h"
#include "core/style/style_transfer.h"

#include <memory>
#include <string>
#include <vector>

namespace fs::gui {

// What one transfer needs; the clips and the model are shared with the UI (read-only).
struct SynthRequest {
    std::shared_ptr<const CanonicalMotion> style, content;
    std::shared_ptr<const Clip> content_clip;   // C as read: the export writes on its rig
    std::string style_name, content_name;
    bool zero_init = false;
    float temperature = 1.0f;   // scales the style's latents (LatentEdit::temperature)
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
    double seconds = 0;                                // encode + synthesize, wall clock
    // Foot contacts on the result (core/style/foot_lock.h's detection, the content's
    // floor), in the result's frames: what the Compare view marks. Empty when the
    // detection failed (contacts_error says why).
    std::vector<style::FootContact> contacts;
    std::string contacts_error;
};

class Synthesizer {
public:
    enum class Event { None, ModelLoaded, ModelFailed, Synthesized, SynthFailed };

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
    const std::string& error() const { return error_; }
    int completed() const { return completed_; }   // transfers finished so far

    // Writes the shown result as BVH (atomic): on the content clip's own rig
    // (core/style/rig_export.h, feet planted), or with `canonical` on the 21-joint
    // canonical skeleton in the content's units and axes (at its frame rate with restore_fps).
    Status export_bvh(const std::string& path, bool canonical, bool restore_fps) const;

private:
    std::shared_ptr<flow::LoadedModel> model_;
    std::string model_path_, requested_model_, model_error_;
    BackgroundJob<flow::LoadedModel> model_job_{BackgroundJob<flow::LoadedModel>::Overlap::Retire};
    BackgroundJob<SynthOutput> job_{BackgroundJob<SynthOutput>::Overlap::Queue};
    std::unique_ptr<SynthOutput> output_;
    std::string error_;
    int completed_ = 0;
};

// The shipped model: assets/models/flowstyle.fsm, else the first *.fsm there (sorted);
// empty when there is none.
std::string default_model_path(const std::string& assets_dir);

}  // namespace fs::gui
