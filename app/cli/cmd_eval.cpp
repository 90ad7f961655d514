// flowstyle-cli eval --data PATH... [--model M] [--json] [--max-pairs N] [--seed N]
//                    [--strength A] [--latents sequence|statistics|sampled] [--temperature T]
//                    [--zero-init] [--style-start W] [--foot-lock] [--judges leave-pair-out|all] [--judge-clips held-out|all]
//                    [--test-fraction F] [--threads N] [--analogy-groups auto|off]
//                    [--max-frames N] [--adapt-steps N [--adapt-batch B] [--adapt-lr R] [--adapt-tensors all|biases] [--adapt-mirror]]
// The quality figures of style transfer (core/eval/transfer_eval.h) on the held-out clips
// of the data (the features split: is_test_clip(path, F), F = 0.1 by default):
//   held-out NLL (frame-weighted over every held-out clip);
//   pairs: contents = held-out locomotion clips (walk, walk-turn-left, walk-turn-right,
//   run) of style "normal", styles = held-out locomotion clips of every other style of the
//   same dataset; "same" pairs share the content label, "across" pairs do not;
//   judges trained on the real held-out locomotion clips, by default again for every pair
//   without the pair's own S and C (--judges all: once, on all of them); --judge-clips all:
//   the judges also learn from the training split's real labeled locomotion clips;
//   every figure for the flow transfer (the transfer options as in `transfer`) and for the
//   baselines content / style / match_mean_spread / match_mean on the same pairs, and the
//   posture analogy on C and on the flow's output (match_analogy / flow_analogy) with the
//   model's posture prior, or one fit on every clip of the data's training split
//   (core/style/posture_prior.h), as the group analogy where the model's style metric has
//   style groups (--analogy-groups off: the plain analogy);
//   the style space: silhouette and CHI by style label of the held-out locomotion clips'
//   style codes, beside those of their posture statistics (core/eval/style_space_scores.h),
//   and "metric": the same through the model's style metric where it has one;
//   on clips that cannot give one (a clip per style) "style_space" is {"not_scored": why}.
// --max-pairs N keeps at most N pairs of each group, drawn with --seed (which also seeds
// --latents sampled). --max-frames N cuts every held-out clip to its first N frames at
// 30 fps (judges, pairs and NLL alike) to bound the synthesis time. --adapt-steps N runs
// every style clip's transfers on a copy of the model fine-tuned on it (transfer's
// default; off here, as the other transfer options default to the reference transfer).
#include "app/cli/command.h"
#include "app/cli/default_model.h"
#include "app/cli/inputs.h"

#include "core/common/rng.h"
#include "core/common/thread_pool.h"
#include "core/eval/frame_judge.h"
#include "core/eval/judge.h"
#include "core/eval/style_space_scores.h"
#include "core/eval/transfer_eval.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <limits>
#include <set>

namespace fs::cli {
namespace {

// The content types eval pairs and judges.
constexpr const char* kLocomotion[] = {"walk", "run", "walk-turn-left", "walk-turn-right"};

bool is_locomotion(const std::string& content) {
    return std::find(std::begin(kLocomotion), std::end(kLocomotion), content) != std::end(kLocomotion);
}

nlohmann::json summary_json(const eval::MethodSummary& s) {
    return {{"method", s.method},
            {"group", s.group},
            {"pairs", s.pairs},
            {"failed", s.failed},
            {"sra", s.sra},
            {"content_accuracy", s.content_accuracy},
            {"sra_frames", s.sra_frames},
            {"content_accuracy_frames", s.content_accuracy_frames},
            {"sc", s.sc},
            {"cc", s.cc},
            {"sliding", s.sliding},
            {"content_sliding", s.content_sliding},
            {"sliding_ratio", s.sliding_ratio},
            {"jitter", s.jitter},
            {"content_jitter", s.content_jitter},
            {"jitter_ratio", s.jitter_ratio},
            {"nll_per_dim", s.nll}};
}

struct Options {
    std::string model_path = default_model_path(), latents_s = "sequence", judges_s = "leave-pair-out", judge_clips_s = "held-out",
                analogy_groups = "auto";
    std::vector<std::string> data_paths;
    bool json = false, zero_init = false, foot_lock = false;
    int max_pairs = 0, threads = 2, max_frames = 0;
    double style_start = 0;
    uint64_t seed = 0;
    double strength = 1, temperature = 1, test_fraction = 0.1;
    AdaptArgs adapt;
};

int run_eval(const Options& o) {
    const std::string& model_path = o.model_path;
    const std::vector<std::string>& data_paths = o.data_paths;
    const bool json = o.json, zero_init = o.zero_init, foot_lock = o.foot_lock;
    const double style_start = o.style_start;
    const std::string& latents_s = o.latents_s;
    const std::string& judges_s = o.judges_s;
    const bool judges_see_training_split = o.judge_clips_s == "all";
    const int max_frames = o.max_frames, max_pairs = o.max_pairs, threads = o.threads;
    const uint64_t seed = o.seed;
    const double strength = o.strength, temperature = o.temperature, test_fraction = o.test_fraction;
    style::TransferOptions topt;
    style::latent_source_from_name(latents_s, topt.latents);   // the option admits only the names
    topt.zero_init = zero_init;
    topt.style_start = static_cast<float>(style_start);
    topt.strength = static_cast<float>(strength);
    topt.seed = seed;
    topt.edit.temperature = static_cast<float>(temperature);

    const auto t0 = std::chrono::steady_clock::now();
    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    ThreadPool pool(threads);
    loaded->model.set_thread_pool(&pool);
    const int tau = loaded->model.context();
    auto files = find_bvh_files(data_paths);
    if (!files) return fail(files.error().str());

    // Every held-out clip: NLL; the labeled locomotion ones: judges and pairs.
    std::vector<eval::EvalClip> clips;
    std::vector<std::string> skipped;
    double nll_sum = 0;
    long long nll_frames = 0;
    nlohmann::json held_out = nlohmann::json::array();   // per clip: path, latent frames, NLL
    auto load_cut = [&](const std::string& path) -> Result<CanonicalMotion> {
        auto motion = load_clip(path);
        if (!motion) return motion.error();
        if (max_frames > 0 && motion->num_frames > max_frames) {   // its first --max-frames frames
            motion->num_frames = max_frames;
            motion->positions.resize(static_cast<size_t>(max_frames) * kCanonicalJoints);
        }
        if (motion->num_frames <= tau + 2) return file_error(path, "too short for the model's context");
        return motion;
    };
    for (const auto& path : *files) {
        if (!is_test_clip(path, test_fraction)) continue;
        auto motion = load_cut(path);
        if (!motion) { skipped.push_back(motion.error().str()); continue; }
        auto c = eval::prepare_clip(loaded->model, loaded->stats, path, std::move(motion).value());
        if (!c) { skipped.push_back(c.error().str()); continue; }
        const long long frames = c->motion.num_frames - tau;
        nll_sum += c->nll * static_cast<double>(frames);   // c->nll is per dimension: weight by frames only
        nll_frames += frames;
        held_out.push_back({{"path", path}, {"frames", frames}, {"nll_per_dim", c->nll}});
        if (c->label.labeled() && is_locomotion(c->label.content)) clips.push_back(std::move(c).value());
    }
    if (nll_frames == 0) return fail("eval: no held-out clip of the data could be evaluated");

    // The analogy methods' posture prior: the model's own (what transfer uses), or for a
    // model without one the prior `flowstyle-cli prior` would attach: every clip of the
    // data's training split, whatever its content, unlabeled.
    const bool model_prior = !loaded->posture_prior.empty();
    Result<style::PosturePrior> prior = loaded->posture_prior;
    if (!model_prior) {
        DatasetOptions dopt;
        dopt.test_fraction = test_fraction;
        dopt.threads = threads;
        auto data = build_dataset(data_paths, dopt);
        if (!data) return fail(data.error().str());
        prior = style::fit_posture_prior(*data);
    }
    if (!prior) return fail("eval: the training split's " + prior.error().message);
    const char* prior_from = model_prior ? "the model's (its training split, every content, no labels)"
                                         : "the data's training split, every content, no labels";

    const size_t pair_clips = clips.size();   // clips[0, pair_clips): the held-out ones (pairs, style space, LOO)
    std::vector<eval::EvalPair> same, across;
    for (size_t c = 0; c < clips.size(); ++c) {
        if (clips[c].label.style != "normal") continue;
        for (size_t s = 0; s < clips.size(); ++s) {
            if (clips[s].label.style == "normal" || clips[s].label.dataset != clips[c].label.dataset) continue;
            (clips[s].label.content == clips[c].label.content ? same : across).push_back({static_cast<int>(c), static_cast<int>(s)});
        }
    }
    Rng rng(seed);
    for (auto* group : {&same, &across}) {
        if (max_pairs > 0 && static_cast<int>(group->size()) > max_pairs) {
            for (size_t i = group->size() - 1; i > 0; --i) std::swap((*group)[i], (*group)[rng.below(i + 1)]);
            group->resize(static_cast<size_t>(max_pairs));
            std::sort(group->begin(), group->end(), [](const auto& a, const auto& b) {
                return a.content != b.content ? a.content < b.content : a.style < b.style;
            });
        }
    }
    std::vector<eval::EvalPair> pairs = same;
    pairs.insert(pairs.end(), across.begin(), across.end());
    if (pairs.empty()) {
        std::string contents;
        for (const char* c : kLocomotion) contents += (contents.empty() ? "" : ", ") + std::string(c);
        return fail("eval: no pairs: of the " + std::to_string(held_out.size()) + " held-out clips, " + std::to_string(clips.size()) +
                    " are labeled locomotion (" + contents + "), and a pair needs a content clip of style 'normal' and a clip of "
                    "another style from the same dataset; the labels come from Bandai file names, dataset-N_<content>_<style>_<id>.bvh");
    }

    // How well the statistics separate the real clips at all (leave-one-out).
    std::vector<std::vector<float>> rows;
    std::vector<std::string> styles, contents;
    for (const auto& c : clips) {
        rows.push_back(c.statistics);
        styles.push_back(c.label.style);
        contents.push_back(c.label.content);
    }
    eval::EvalOptions eopt;
    eopt.transfer = topt;
    eopt.adapt = o.adapt.resolved();
    eopt.foot_lock = foot_lock;
    eopt.posture_prior = &*prior;
    const bool group_analogy = o.analogy_groups == "auto" && loaded->style_metric.has_groups();
    if (group_analogy) eopt.style_metric = &loaded->style_metric;
    eopt.leave_pair_out = judges_s == "leave-pair-out";
    auto loo_style = eval::leave_one_out_accuracy(rows, styles, eopt.judge);
    if (!loo_style) return fail("eval: style judge: " + loo_style.error().message);
    auto loo_content = eval::leave_one_out_accuracy(rows, contents, eopt.judge);
    if (!loo_content) return fail("eval: content judge: " + loo_content.error().message);

    std::vector<std::vector<float>> judge_poses;
    for (const auto& c : clips) judge_poses.push_back(c.poses);
    auto floo = eval::frame_judge_loo_accuracy(judge_poses, {styles, contents});
    if (!floo) return fail("eval: frame judges: " + floo.error().message);
    const double floo_style = (*floo)[0], floo_content = (*floo)[1];

    // A small set (one clip per style, as the sample clips are) has no silhouette: the rest
    // is still measured and the style space says why it is missing.
    const auto space = eval::score_style_space(loaded->model, loaded->stats, clips, loaded->style_metric);

    // --judge-clips all: the judges also learn from the training split's real labeled
    // locomotion clips (never an output, never a latent). The held-out walks of one style
    // are few (dataset 2: 7, one of style normal), so without the pair's own clips the
    // default judges know little of a normal straight walk (bench/results/posture-analogy.md).
    if (judges_see_training_split)
        for (const auto& path : *files) {
            // The file name says whether a clip can judge: only those are read.
            const ClipLabel label = parse_label(path);
            if (is_test_clip(path, test_fraction) || !label.labeled() || !is_locomotion(label.content)) continue;
            auto motion = load_cut(path);
            if (!motion) { skipped.push_back(motion.error().str()); continue; }
            auto c = eval::prepare_judge_clip(path, std::move(motion).value());
            if (!c) { skipped.push_back(c.error().str()); continue; }
            clips.push_back(std::move(c).value());
        }
    std::vector<int> judge_clips(clips.size());
    for (size_t i = 0; i < clips.size(); ++i) judge_clips[i] = static_cast<int>(i);

    if (!json) eopt.progress = [](int done, int total) { std::fprintf(stderr, "\r%d / %d pairs", done, total); if (done == total) std::fprintf(stderr, "\n"); };
    auto results = eval::evaluate_pairs(loaded->model, loaded->stats, clips, judge_clips, pairs, eopt);
    if (!results) return fail(results.error().str());
    const auto summary = eval::summarize(*results, clips);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::set<std::string> style_set(styles.begin(), styles.end());

    if (json) {
        nlohmann::json j;
        j["model"] = model_path;
        j["config"] = loaded->model.config().name;
        j["data"] = data_paths;
        j["test_fraction"] = test_fraction;
        j["held_out_nll_per_dim"] = nll_sum / static_cast<double>(nll_frames);
        j["held_out_nll_frames"] = nll_frames;
        j["held_out_clips"] = held_out;
        j["transfer"] = {{"strength", strength}, {"latents", latents_s}, {"temperature", temperature},
                         {"zero_init", zero_init}, {"style_start", style_start}, {"foot_lock", foot_lock}, {"seed", seed},
                         {"adapt", o.adapt.to_json()}};
        j["posture_prior"] = {{"clips", prior->clips}, {"from", prior_from}, {"group_analogy", group_analogy}};
        j["judges"] = {{"training", judges_s}, {"clips", judge_clips.size()}, {"judge_clips", o.judge_clips_s},
                       {"loo_clips", pair_clips}, {"styles", style_set},
                       {"style_loo_accuracy", *loo_style}, {"content_loo_accuracy", *loo_content},
                       {"features", "per-clip mean, std, mean |frame-to-frame change| of the 63 facing-frame coordinates"},
                       {"frames", {{"style_loo_accuracy", floo_style}, {"content_loo_accuracy", floo_content},
                                   {"features", "a vote of the clip's frames, each labelled as its nearest real frame (standardized "
                                                "facing-frame coordinates, every 2nd frame of the judge clips)"}}}};
        if (space)
            j["style_space"] = {{"clips", space->clips}, {"styles", space->styles},
                                {"code", "style code (embed): mean and std of the neutral-context latents, root motion taken out "
                                         "over these clips (the map's, core/style/style_space.h)"},
                                {"silhouette", space->silhouette}, {"chi", space->chi},
                                {"raw_silhouette", space->raw_silhouette}, {"raw_chi", space->raw_chi},
                                {"statistics_silhouette", space->statistics_silhouette},
                                {"statistics_chi", space->statistics_chi}};
        else
            j["style_space"] = {{"not_scored", space.error().str()}};
        if (space && space->metric)
            j["style_space"]["metric"] = {{"code", "style codes through the model's style metric (core/style/style_metric.h)"},
                                          {"silhouette", space->metric_silhouette}, {"chi", space->metric_chi},
                                          {"dims", loaded->style_metric.dims}, {"fit_clips", loaded->style_metric.clips}};
        j["max_pairs_per_group"] = max_pairs;
        j["max_frames"] = max_frames;
        j["summary"] = nlohmann::json::array();
        for (const auto& s : summary) j["summary"].push_back(summary_json(s));
        j["pairs"] = nlohmann::json::array();
        for (const auto& r : *results) {
            nlohmann::json p = {{"content_clip", clips[static_cast<size_t>(r.pair.content)].path},
                                {"style_clip", clips[static_cast<size_t>(r.pair.style)].path},
                                {"same_content", r.same_content}};
            for (int m = 0; m < eval::kMethods; ++m) {
                const auto& o = r.methods[static_cast<size_t>(m)];
                p["methods"][eval::kMethodNames[static_cast<size_t>(m)]] = {
                    {"style_judged", o.style_judged}, {"content_judged", o.content_judged}, {"sc", o.sc}, {"cc", o.cc},
                    {"style_judged_frames", o.style_judged_frames}, {"content_judged_frames", o.content_judged_frames},
                    {"sliding", o.sliding}, {"jitter", o.jitter}, {"nll_per_dim", o.nll}};
                if (o.failed) {
                    p["methods"][eval::kMethodNames[static_cast<size_t>(m)]]["failed"] = true;
                    p["methods"][eval::kMethodNames[static_cast<size_t>(m)]]["failure"] = o.failure;
                }
            }
            j["pairs"].push_back(p);
        }
        j["skipped"] = skipped;
        j["seconds"] = secs;
        std::cout << j.dump(1) << "\n";
    } else {
        std::printf("model %s (%s); held-out NLL %.4f nats/dim over %lld frames\n", model_path.c_str(),
                    loaded->model.config().name.c_str(), nll_sum / static_cast<double>(nll_frames), nll_frames);
        std::printf("judges: %zu real clips (%s), leave-one-out accuracy on the %zu held-out ones style %.3f, content %.3f (%s)\n",
                    judge_clips.size(), judges_see_training_split ? "held-out and training split" : "held-out", pair_clips,
                    *loo_style, *loo_content, judges_s.c_str());
        std::printf("frame-vote judges (nearest real frames): leave-one-out accuracy style %.3f, content %.3f\n", floo_style, floo_content);
        std::printf("posture prior of the analogy methods: %lld clips, %s; %s\n", static_cast<long long>(prior->clips), prior_from,
                    group_analogy ? "the group analogy (the model's style groups)" : "the plain analogy");
        if (space) {
            std::printf("style space (%d clips, %d styles): style codes silhouette %.3f CHI %.2f (root motion left in: %.3f, %.2f); "
                        "posture statistics silhouette %.3f CHI %.2f\n",
                        space->clips, space->styles, space->silhouette, space->chi, space->raw_silhouette, space->raw_chi,
                        space->statistics_silhouette, space->statistics_chi);
            if (space->metric)
                std::printf("style space through the model's style metric: silhouette %.3f CHI %.2f\n", space->metric_silhouette, space->metric_chi);
        } else
            std::printf("style space: not scored (%s)\n", space.error().str().c_str());
        std::printf("%-7s %-18s %5s %6s %6s %7s %7s %6s %6s %8s %8s %8s\n", "group", "method", "pairs", "SRA", "cont", "SRA-fr",
                    "cont-fr", "SC", "CC", "slide/C", "jitter/C", "NLL");
        for (const auto& s : summary)
            std::printf("%-7s %-18s %5d %6.3f %6.3f %7.3f %7.3f %6.3f %6.3f %8.3f %8.3f %8.4f\n", s.group.c_str(), s.method.c_str(),
                        s.pairs, s.sra, s.content_accuracy, s.sra_frames, s.content_accuracy_frames, s.sc, s.cc, s.sliding_ratio,
                        s.jitter_ratio, s.nll);
        for (const auto& s : summary)
            if (s.failed > 0 && s.group == "all") std::printf("%s: %d of %d outputs failed (counted as misses)\n", s.method.c_str(), s.failed, s.pairs);
        std::printf("(%.1f s)\n", secs);
    }
    return 0;
}

void declare_eval(CLI::App& app, Options& o) {
    const double inf = std::numeric_limits<double>::infinity();
    app.add_option("--data", o.data_paths, "BVH files or folders")->required();
    app.add_option("--model", o.model_path, "M.fsm")->capture_default_str();
    add_json(app, o.json);
    app.add_option("--max-pairs", o.max_pairs, "at most N pairs per group, drawn with --seed (0: all)")
        ->check(integer_in(0, 1 << 30))->capture_default_str();
    add_seed(app, o.seed, "seed of the pair draw and --latents sampled");
    app.add_option("--strength", o.strength, "transfer strength alpha")->check(number_in(0, 2))->capture_default_str();
    app.add_option("--latents", o.latents_s, "sequence|statistics|sampled")
        ->check(CLI::IsMember({"sequence", "statistics", "sampled"}))->capture_default_str();
    app.add_option("--temperature", o.temperature, "latent temperature")
        ->check(number_in(0, inf, false, true))->capture_default_str();
    app.add_flag("--zero-init", o.zero_init, "start from zero poses");
    app.add_option("--style-start", o.style_start, "start from W x the style clip's first poses (TransferOptions::style_start)")
        ->check(number_in(0, 1))->capture_default_str();
    app.add_flag("--foot-lock", o.foot_lock, "measure the flow's output with its feet planted, as the rig export writes it");
    app.add_option("--judges", o.judges_s, "train the judges without each pair's clips, or once on all")
        ->check(CLI::IsMember({"leave-pair-out", "all"}))->capture_default_str();
    app.add_option("--judge-clips", o.judge_clips_s,
                   "what the judges learn from: the real held-out clips, or all the real labeled clips (the training split too)")
        ->check(CLI::IsMember({"held-out", "all"}))->capture_default_str();
    app.add_option("--test-fraction", o.test_fraction, "the held-out split (is_test_clip)")
        ->check(number_in(0, 1, true, true))->capture_default_str();
    add_adapt_options(app, o.adapt);
    add_analogy_groups(app, o.analogy_groups);
    add_threads(app, o.threads);
    app.add_option("--max-frames", o.max_frames, "cut every held-out clip to its first N frames at 30 fps (0: whole)")
        ->check(integer_in(0, 1 << 30))->capture_default_str();
}

const Register reg(command<Options>("eval", "style transfer quality on held-out pairs: SRA, content accuracy, sliding, jitter, CC/SC, NLL, with baselines", declare_eval, run_eval));

}  // namespace
}  // namespace fs::cli
