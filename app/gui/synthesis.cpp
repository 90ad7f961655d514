#include "app/gui/synthesis.h"

#include "core/style/canonical_export.h"
#include "core/style/rig_export.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

namespace fs::gui {

namespace {

// One transfer: encode the style, synthesize the content, detect the result's contacts.
Result<SynthOutput> run_transfer(const SynthRequest& request, const flow::LoadedModel& model, JobControl& control) {
    const auto t0 = std::chrono::steady_clock::now();
    auto enc = style::encode_style(model.model, model.stats, *request.style);
    if (!enc) return file_error(request.style_name, enc.error().message);
    style::TransferOptions opt;
    opt.zero_init = request.zero_init;
    opt.edit.temperature = request.temperature;
    opt.progress = &control.progress;
    opt.cancel = &control.cancel;
    auto r = style::synthesize_content(model.model, model.stats, *enc, *request.content, opt);
    if (!r) return r.error().cancelled() ? r.error() : file_error(request.content_name, r.error().message);
    SynthOutput out;
    out.result = std::move(r).value();
    out.content = request.content;
    out.content_clip = request.content_clip;
    out.style_latent_frames = enc->frames;
    out.style_nll_per_dim = enc->nll_per_dim;
    out.zero_init = request.zero_init;
    out.temperature = request.temperature;
    LoadedClip& c = out.clip;
    c.path = request.content_name;
    const std::string content = std::filesystem::path(request.content_name).stem().string();
    const std::string style_name = std::filesystem::path(request.style_name).stem().string();
    c.name = "as " + style_name;   // short: the viewport overlay has one line for it
    out.description = content + " in the style of " + style_name;
    c.source_frames = out.result.motion.num_frames;
    c.source_fps = out.result.motion.fps;
    c.source_joints = kCanonicalJoints;
    c.mapping = request.content->mapping;
    c.units = request.content->units;
    c.canonical = true;
    c.display = display_from_canonical(out.result.motion);
    // The contacts the export plants (the same detection, on the content's floor).
    auto floor = style::foot_floor(*request.content);
    auto locked = floor ? style::lock_feet(out.result.motion, *floor) : Result<style::FootLockResult>(floor.error());
    if (locked)
        out.contacts = std::move(locked->contacts);
    else
        out.contacts_error = locked.error().str();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.load_seconds = out.seconds;
    return out;
}

}  // namespace

Synthesizer::Synthesizer() = default;
Synthesizer::~Synthesizer() = default;   // jobs cancel and join in their destructors

void Synthesizer::request_model(const std::string& path) {
    requested_model_ = path;
    model_error_.clear();
    // A load in flight is superseded: it finishes on its own and is dropped.
    model_job_.start([path](JobControl&) { return flow::load_model(path); }, path);
}

void Synthesizer::request(SynthRequest r) {
    error_.clear();
    if (!model_) {
        error_ = "no model loaded";
        return;
    }
    if (!r.style || !r.content) {
        error_ = "synthesis needs a style and a content clip that map to the canonical skeleton";
        return;
    }
    // Queued behind a running transfer, which is cancelled; the newest request wins.
    std::string label = r.content_name;
    job_.start([r = std::move(r), model = model_](JobControl& control) { return run_transfer(r, *model, control); },
               std::move(label));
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
        return Event::ModelLoaded;
    }
    if (std::optional<Result<SynthOutput>> r = job_.poll()) {
        if (!*r) {
            error_ = r->error().str();
            return Event::SynthFailed;
        }
        output_ = std::make_unique<SynthOutput>(std::move(*r).value());
        ++completed_;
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
