#include "app/gui/synthesis.h"

#include "core/style/canonical_export.h"
#include "core/style/rig_export.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

namespace fs::gui {

struct Synthesizer::ModelJob {
    std::string path;
    std::atomic<bool> done{false};
    std::optional<Result<flow::LoadedModel>> result;
    std::thread thread;

    explicit ModelJob(std::string p) : path(std::move(p)) {
        thread = std::thread([this] {
            try {
                result.emplace(flow::load_model(path));
            } catch (const std::exception& e) {
                result.emplace(file_error(path, std::string("could not load the model: ") + e.what()));
            }
            done.store(true, std::memory_order_release);
        });
    }
    ~ModelJob() {
        if (thread.joinable()) thread.join();
    }
};

// Encodings by clip path; shared by the jobs of one model (one job runs at a time, the
// mutex only guards against a job finishing while the next starts).
struct Synthesizer::EncodingCache {
    std::mutex mutex;
    std::map<std::string, std::shared_ptr<const style::StyleEncoding>> by_path;
};

struct Synthesizer::Job {
    SynthRequest request;
    std::shared_ptr<flow::LoadedModel> model;
    std::shared_ptr<EncodingCache> encodings;
    std::atomic<float> progress{0.0f};
    std::atomic<bool> cancel{false};
    std::atomic<bool> done{false};
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::optional<Result<SynthOutput>> result;
    std::mutex partial_mutex;
    std::shared_ptr<const LoadedClip> partial;   // guarded by partial_mutex
    int partial_count = 0;                        // guarded by partial_mutex
    std::thread thread;

    Job(SynthRequest r, std::shared_ptr<flow::LoadedModel> m, std::shared_ptr<EncodingCache> e)
        : request(std::move(r)), model(std::move(m)), encodings(std::move(e)) {
        thread = std::thread([this] {
            try {
                result.emplace(run());
            } catch (const std::exception& e) {
                result.emplace(make_error(std::string("synthesis failed: ") + e.what()));
            }
            done.store(true, std::memory_order_release);
        });
    }
    ~Job() {
        cancel.store(true);
        if (thread.joinable()) thread.join();
    }

    // The clip's encoding: from the cache, else encoded (reading the file when the UI has
    // not loaded it).
    Result<std::shared_ptr<const style::StyleEncoding>> encoding_of(const StyleSource& src) {
        {
            std::lock_guard<std::mutex> lock(encodings->mutex);
            if (auto it = encodings->by_path.find(src.path); it != encodings->by_path.end()) return it->second;
        }
        std::shared_ptr<const CanonicalMotion> motion = src.motion;
        if (!motion) {
            auto clip = load_clip(src.path);
            if (!clip) return clip.error();
            if (!clip->motion) return file_error(src.path, "does not map to the canonical skeleton: " + clip->canonical_error);
            motion = clip->motion;
        }
        auto enc = style::encode_style(model->model, model->stats, *motion);
        if (!enc) return file_error(src.path, enc.error().message);
        auto shared = std::make_shared<const style::StyleEncoding>(std::move(enc).value());
        std::lock_guard<std::mutex> lock(encodings->mutex);
        encodings->by_path[src.path] = shared;
        return shared;
    }

    LoadedClip result_clip(const CanonicalMotion& motion) const {
        LoadedClip c;
        c.path = request.content_name;
        const std::string style_name = std::filesystem::path(request.style_name).stem().string();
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

    Result<SynthOutput> run() {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<style::StyleEncoding> encs;
        std::vector<float> weights;
        for (const StyleSource& src : request.styles) {
            if (cancel.load(std::memory_order_relaxed)) return cancelled_error();
            auto enc = encoding_of(src);
            if (!enc) return enc.error();
            encs.push_back(**enc);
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
        opt.latents = request.latents;
        opt.seed = request.seed;
        opt.progress = &progress;
        opt.cancel = &cancel;
        opt.chunk_frames = 8;   // small chunks: the first frames show within a few ms
        opt.on_frames = [this](const CanonicalMotion& m) {
            auto clip = std::make_shared<const LoadedClip>(result_clip(m));
            std::lock_guard<std::mutex> lock(partial_mutex);
            partial = std::move(clip);
            ++partial_count;
        };
        auto r = style::synthesize_content(model->model, model->stats, *blended, *request.content, opt);
        if (!r) return r.error().cancelled() ? r.error() : file_error(request.content_name, r.error().message);
        SynthOutput out;
        out.result = std::move(r).value();
        out.content = request.content;
        out.content_clip = request.content_clip;
        out.style_latent_frames = blended->frames;
        out.style_nll_per_dim = blended->nll_per_dim;
        out.zero_init = request.zero_init;
        out.temperature = request.temperature;
        out.strength = request.strength;
        out.styles_blended = static_cast<int>(request.styles.size());
        const std::string content = std::filesystem::path(request.content_name).stem().string();
        const std::string style_name = std::filesystem::path(request.style_name).stem().string();
        out.description = content + " in the style of " +
                          (request.styles.size() > 1 ? "a blend of " + std::to_string(request.styles.size()) + " clips" : style_name);
        out.clip = result_clip(out.result.motion);
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        out.clip.load_seconds = out.seconds;
        return out;
    }
};

Synthesizer::Synthesizer() : encodings_(std::make_shared<EncodingCache>()) {}
Synthesizer::~Synthesizer() = default;   // jobs cancel and join in their destructors

void Synthesizer::request_model(const std::string& path) {
    requested_model_ = path;
    model_error_.clear();
    // A load in flight is superseded: it finishes in retired_models_ and is dropped.
    if (model_job_) retired_models_.push_back(std::move(model_job_));
    model_job_ = std::make_unique<ModelJob>(path);
}

void Synthesizer::request(SynthRequest r) {
    error_.clear();
    first_frame_ms_ = complete_ms_ = -1;
    last_edit_ = r.edit_time;
    if (job_) {
        job_->cancel.store(true);
        pending_ = std::move(r);   // starts once the running job has stopped
        return;
    }
    start(std::move(r));
}

void Synthesizer::start(SynthRequest r) {
    if (!model_) {
        error_ = "no model loaded";
        return;
    }
    if (r.styles.empty() || !r.content) {
        error_ = "synthesis needs a style and a content clip that map to the canonical skeleton";
        return;
    }
    job_ = std::make_unique<Job>(std::move(r), model_, encodings_);
    partial_.reset();
    partial_seen_ = 0;
}

void Synthesizer::cancel() {
    pending_.reset();
    if (job_) job_->cancel.store(true);
}

float Synthesizer::progress() const { return job_ ? job_->progress.load(std::memory_order_relaxed) : 0.0f; }

double Synthesizer::elapsed_s() const {
    return job_ ? std::chrono::duration<double>(std::chrono::steady_clock::now() - job_->start).count() : 0.0;
}

Synthesizer::Event Synthesizer::poll() {
    std::erase_if(retired_models_, [](const std::unique_ptr<ModelJob>& j) { return j->done.load(std::memory_order_acquire); });
    if (model_job_ && model_job_->done.load(std::memory_order_acquire)) {
        std::unique_ptr<ModelJob> j = std::move(model_job_);
        j->thread.join();
        Result<flow::LoadedModel>& r = *j->result;
        if (!r) {
            model_error_ = r.error().str();
            return Event::ModelFailed;
        }
        model_ = std::make_shared<flow::LoadedModel>(std::move(r).value());
        model_path_ = j->path;
        encodings_ = std::make_shared<EncodingCache>();   // the old model's latents mean nothing to this one
        return Event::ModelLoaded;
    }
    auto since_edit_ms = [this] {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - last_edit_).count();
    };
    if (job_ && !job_->done.load(std::memory_order_acquire) && !pending_) {
        std::lock_guard<std::mutex> lock(job_->partial_mutex);
        if (job_->partial_count != partial_seen_) {
            partial_seen_ = job_->partial_count;
            partial_ = job_->partial;
            if (first_frame_ms_ < 0) first_frame_ms_ = since_edit_ms();
            return Event::Partial;
        }
    }
    if (job_ && job_->done.load(std::memory_order_acquire)) {
        std::unique_ptr<Job> j = std::move(job_);
        j->thread.join();
        const bool superseded = pending_.has_value();
        if (superseded) {
            SynthRequest next = std::move(*pending_);
            pending_.reset();
            start(std::move(next));
        }
        Result<SynthOutput>& r = *j->result;
        if (superseded) return Event::None;   // its result is stale either way
        if (!r) {
            error_ = r.error().str();
            return Event::SynthFailed;
        }
        output_ = std::make_unique<SynthOutput>(std::move(r).value());
        partial_.reset();
        ++completed_;
        complete_ms_ = since_edit_ms();
        if (first_frame_ms_ < 0) first_frame_ms_ = complete_ms_;
        return Event::Synthesized;
    }
    return Event::None;
}

Status Synthesizer::export_bvh(const std::string& path, bool canonical, bool restore_fps) const {
    if (!output_) return file_error(path, "nothing to export: no synthesized result yet");
    if (!canonical) {
        if (!output_->content_clip) return file_error(path, "the content clip's rig is not known: export on the canonical skeleton");
        return style::write_rig_bvh(path, output_->result.motion, *output_->content_clip);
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
