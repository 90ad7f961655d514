#include "core/eval/transfer_eval.h"

#include "core/eval/frame_judge.h"
#include "core/eval/jitter.h"
#include "core/eval/judge.h"
#include "core/eval/posture_matching.h"
#include "core/features/clip_statistics.h"
#include "core/style/foot_lock.h"

#include <map>
#include <optional>

namespace fs::eval {
namespace {

struct Figures {
    std::vector<float> statistics;
    std::vector<float> poses;
    double sliding = 0, jitter = 0, nll = 0;
};

// What the judges read of a motion: its clip statistics and its facing-frame coordinates.
Status judged_inputs(const CanonicalMotion& m, std::vector<float>& statistics, std::vector<float>& poses) {
    PoseFeatures pf = compute_features(m);
    auto s = clip_statistics(pf);
    if (!s) return s.error();
    statistics = std::move(s).value();
    poses = std::move(pf.poses);
    return ok_status();
}

Result<Figures> figures_of(const flow::FlowModel& model, const Standardization& stats, const CanonicalMotion& m,
                           const ContactThresholds& contact) {
    Figures f;
    if (Status st = judged_inputs(m, f.statistics, f.poses); !st) return st.error();
    auto sl = toe_sliding(m, contact);
    if (!sl) return sl.error();
    f.sliding = sl->sliding;
    auto j = jitter(m);
    if (!j) return j.error();
    f.jitter = *j;
    auto nll = style::motion_nll_per_dim(model, stats, m);
    if (!nll) return nll.error();
    f.nll = *nll;
    return f;
}

// The frame-vote judges of a pair: one frame judge over the judge clips, their labels, and
// the clips left out for this pair.
struct FrameJudges {
    const FrameJudge* judge = nullptr;
    const std::vector<std::string>* styles = nullptr;
    const std::vector<std::string>* contents = nullptr;
    std::vector<int> excluded;
};

OutputFigures judged(const Figures& f, const Judge& style_judge, const Judge& content_judge, const FrameJudges& fj,
                     const EvalClip& c, const EvalClip& s) {
    OutputFigures o;
    const std::vector<int> nearest = fj.judge->nearest_clips(f.poses, fj.excluded);
    o.style_judged_frames = fj.judge->vote(nearest, *fj.styles);
    o.content_judged_frames = fj.judge->vote(nearest, *fj.contents);
    o.style_ok_frames = o.style_judged_frames == s.label.style;
    o.content_ok_frames = o.content_judged_frames == c.label.content;
    o.style_judged = style_judge.predict(f.statistics);
    o.content_judged = content_judge.predict(f.statistics);
    o.style_ok = o.style_judged == s.label.style;
    o.content_ok = o.content_judged == c.label.content;
    o.sc = style_judge.probability(f.statistics, s.label.style);
    o.cc = content_judge.probability(f.statistics, c.label.content);
    o.sliding = f.sliding;
    o.jitter = f.jitter;
    o.nll = f.nll;
    return o;
}

// The flow's transfer for one pair (its feet not yet locked).
Result<CanonicalMotion> flow_output(const flow::FlowModel& model, const flow::FlowModel& synthesis_model, const Standardization& stats,
                                    const style::StyleEncoding& enc, const EvalClip& c, const EvalOptions& opt) {
    style::TransferOptions topt = opt.transfer;
    if (&synthesis_model != &model) topt.content_model = &model;   // C's own latents under its own style
    auto out = style::synthesize_content(synthesis_model, stats, enc, c.motion, topt);
    if (!out) return out.error();
    return std::move(out->motion);
}

// An output's feet locked on C's floor when the options ask, measured.
Result<Figures> locked_figures(const flow::FlowModel& model, const Standardization& stats, CanonicalMotion m, const EvalClip& c,
                               const EvalOptions& opt) {
    if (opt.foot_lock) {
        auto floor = style::foot_floor(c.motion);
        if (!floor) return floor.error();
        auto locked = style::lock_feet(m, *floor);
        if (!locked) return make_error("foot lock: " + locked.error().message);
        m = std::move(locked->motion);
    }
    return figures_of(model, stats, m, opt.contact);
}

OutputFigures failed_output(const EvalClip& c, const EvalClip& s, const Error& e) {
    OutputFigures o;
    o.failed = true;
    o.failure = c.path + " with style " + s.path + ": " + e.message;
    return o;
}

}  // namespace

Result<EvalClip> prepare_clip(const flow::FlowModel& model, const Standardization& stats, const std::string& path,
                              CanonicalMotion motion, const ContactThresholds& contact) {
    auto f = figures_of(model, stats, motion, contact);
    if (!f) return in_file(f.error(), path);
    EvalClip c;
    c.path = path;
    c.label = parse_label(path);
    c.motion = std::move(motion);
    c.statistics = std::move(f->statistics);
    c.poses = std::move(f->poses);
    c.sliding = f->sliding;
    c.jitter = f->jitter;
    c.nll = f->nll;
    return c;
}

Result<EvalClip> prepare_judge_clip(const std::string& path, CanonicalMotion motion) {
    EvalClip c;
    if (Status st = judged_inputs(motion, c.statistics, c.poses); !st) return in_file(st.error(), path);
    c.path = path;
    c.label = parse_label(path);
    c.motion = std::move(motion);
    return c;
}

Result<std::vector<PairResult>> evaluate_pairs(const flow::FlowModel& model, const Standardization& stats,
                                               const std::vector<EvalClip>& clips, const std::vector<int>& judge_clips,
                                               const std::vector<EvalPair>& pairs, const EvalOptions& opt) {
    if (!opt.posture_prior) return make_error("evaluate_pairs: no posture prior for the analogy methods");
    const int nc = static_cast<int>(clips.size());
    for (int j : judge_clips)
        if (j < 0 || j >= nc) return make_error("evaluate_pairs: judge clip index " + std::to_string(j) + " out of range");
    for (const auto& p : pairs)
        if (p.content < 0 || p.content >= nc || p.style < 0 || p.style >= nc)
            return make_error("evaluate_pairs: pair index out of range");

    auto judges_without = [&](int a, int b) -> Result<std::pair<Judge, Judge>> {
        std::vector<std::vector<float>> rows;
        std::vector<std::string> styles, contents;
        for (int j : judge_clips) {
            if (opt.leave_pair_out && (j == a || j == b)) continue;
            rows.push_back(clips[static_cast<size_t>(j)].statistics);
            styles.push_back(clips[static_cast<size_t>(j)].label.style);
            contents.push_back(clips[static_cast<size_t>(j)].label.content);
        }
        auto sj = train_judge(rows, styles, opt.judge);
        if (!sj) return make_error("style judge: " + sj.error().message);
        auto cj = train_judge(rows, contents, opt.judge);
        if (!cj) return make_error("content judge: " + cj.error().message);
        return std::make_pair(std::move(sj).value(), std::move(cj).value());
    };
    Result<std::pair<Judge, Judge>> fixed = make_error("unset");
    if (!opt.leave_pair_out) {
        fixed = judges_without(-1, -1);
        if (!fixed) return fixed.error();
    }

    std::vector<std::vector<float>> judge_poses;
    std::vector<std::string> judge_styles, judge_contents;
    for (int j : judge_clips) {
        judge_poses.push_back(clips[static_cast<size_t>(j)].poses);
        judge_styles.push_back(clips[static_cast<size_t>(j)].label.style);
        judge_contents.push_back(clips[static_cast<size_t>(j)].label.content);
    }
    auto frame_judge = build_frame_judge(judge_poses);
    if (!frame_judge) return frame_judge.error();

    // Per style clip, once: the model its transfers run on (adapted to it, or the given
    // one) and its encoding under that model.
    std::map<int, flow::FlowModel> adapted;
    std::map<int, style::StyleEncoding> encodings;
    // Per clip, once: its style group under the model's metric (the group analogy's), as
    // either side of a pair.
    const bool use_groups = opt.style_metric && opt.style_metric->has_groups();
    std::map<int, int> groups_of;
    const auto group_of = [&](int i) -> Result<int> {
        auto it = groups_of.find(i);
        if (it != groups_of.end()) return it->second;
        auto g = style::style_group_of(model, stats, *opt.style_metric, clips[static_cast<size_t>(i)].motion);
        if (!g) return in_file(g.error(), clips[static_cast<size_t>(i)].path);
        return groups_of.emplace(i, *g).first->second;
    };
    std::vector<PairResult> out;
    out.reserve(pairs.size());
    for (size_t pi = 0; pi < pairs.size(); ++pi) {
        const EvalPair& p = pairs[pi];
        const EvalClip& c = clips[static_cast<size_t>(p.content)];
        const EvalClip& s = clips[static_cast<size_t>(p.style)];
        auto judges = opt.leave_pair_out ? judges_without(p.content, p.style) : fixed;
        if (!judges) return judges.error();
        const Judge& sj = judges->first;
        const Judge& cj = judges->second;
        FrameJudges fj{&*frame_judge, &judge_styles, &judge_contents, {}};
        if (opt.leave_pair_out)
            for (size_t k = 0; k < judge_clips.size(); ++k)
                if (judge_clips[k] == p.content || judge_clips[k] == p.style) fj.excluded.push_back(static_cast<int>(k));

        const flow::FlowModel* synthesis_model = &model;
        if (opt.adapt.active()) {
            auto it = adapted.find(p.style);
            if (it == adapted.end()) {
                style::AdaptOptions a = opt.adapt;
                a.seed += static_cast<uint64_t>(p.style);
                auto m = style::adapt_to_style(model, stats, s.motion, a);
                if (!m) return in_file(m.error(), s.path);
                if (opt.transfer.strength != 1.0f)   // the strength scales the adaptation too, as in transfer
                    if (Status st = style::combine_adaptations(model, {&*m}, {1.0f}, opt.transfer.strength, *m); !st) return st.error();
                it = adapted.emplace(p.style, std::move(m).value()).first;
            }
            synthesis_model = &it->second;
        }
        auto enc_it = encodings.find(p.style);
        if (enc_it == encodings.end()) {
            auto e = style::encode_style(*synthesis_model, stats, s.motion);
            if (!e) return in_file(e.error(), s.path);
            enc_it = encodings.emplace(p.style, std::move(e).value()).first;
        }
        PairResult r;
        r.pair = p;
        r.same_content = c.label.content == s.label.content;
        std::optional<style::AnalogyGroups> groups;
        if (use_groups) {
            auto gc = group_of(p.content);
            if (!gc) return gc.error();
            auto gs = group_of(p.style);
            if (!gs) return gs.error();
            groups = style::AnalogyGroups{&c.motion, *gc, {*gs}, &opt.style_metric->group_priors};
        }
        const style::AnalogyGroups* groups_p = groups ? &*groups : nullptr;
        auto flow_m = flow_output(model, *synthesis_model, stats, enc_it->second, c, opt);
        if (!flow_m && flow_m.error().cancelled()) return flow_m.error();
        if (flow_m) {
            auto f = locked_figures(model, stats, *flow_m, c, opt);
            r.methods[kFlow] = f ? judged(*f, sj, cj, fj, c, s) : failed_output(c, s, f.error());
            auto a = style::posture_analogy(*flow_m, s.motion, *opt.posture_prior, opt.transfer.strength, groups_p);   // as transfer does
            if (a) {
                auto fa = locked_figures(model, stats, std::move(a).value(), c, opt);
                r.methods[kFlowAnalogy] = fa ? judged(*fa, sj, cj, fj, c, s) : failed_output(c, s, fa.error());
            } else {
                r.methods[kFlowAnalogy] = failed_output(c, s, a.error());
            }
        } else {
            r.methods[kFlow] = failed_output(c, s, flow_m.error());
            r.methods[kFlowAnalogy] = failed_output(c, s, flow_m.error());
        }
        r.methods[kContent] = judged({c.statistics, c.poses, c.sliding, c.jitter, c.nll}, sj, cj, fj, c, s);
        r.methods[kStyle] = judged({s.statistics, s.poses, s.sliding, s.jitter, s.nll}, sj, cj, fj, c, s);
        for (auto [method, mode] : {std::pair{kMatchMeanSpread, PostureMatch::mean_and_spread}, std::pair{kMatchMean, PostureMatch::mean_only}}) {
            auto m = match_posture_statistics(c.motion, s.motion, mode);
            if (!m) return in_file(m.error(), c.path);
            auto f = figures_of(model, stats, *m, opt.contact);
            if (!f) return in_file(f.error(), c.path);
            r.methods[method] = judged(*f, sj, cj, fj, c, s);
        }
        {
            auto m = style::posture_analogy(c.motion, s.motion, *opt.posture_prior, 1.0f, groups_p);
            if (!m) return in_file(m.error(), c.path);
            auto f = locked_figures(model, stats, std::move(m).value(), c, opt);
            if (!f) return in_file(f.error(), c.path);
            r.methods[kMatchAnalogy] = judged(*f, sj, cj, fj, c, s);
        }
        out.push_back(std::move(r));
        if (opt.progress) opt.progress(static_cast<int>(pi + 1), static_cast<int>(pairs.size()));
    }
    return out;
}

std::vector<MethodSummary> summarize(const std::vector<PairResult>& results, const std::vector<EvalClip>& clips) {
    std::vector<MethodSummary> out;
    for (const char* group : {"same", "across", "all"}) {
        const std::string g = group;
        for (int m = 0; m < kMethods; ++m) {
            MethodSummary s;
            s.method = kMethodNames[static_cast<size_t>(m)];
            s.group = g;
            for (const auto& r : results) {
                if ((g == "same" && !r.same_content) || (g == "across" && r.same_content)) continue;
                const OutputFigures& o = r.methods[static_cast<size_t>(m)];
                const EvalClip& c = clips[static_cast<size_t>(r.pair.content)];
                ++s.pairs;
                s.sra += o.style_ok;
                s.content_accuracy += o.content_ok;
                s.sra_frames += o.style_ok_frames;
                s.content_accuracy_frames += o.content_ok_frames;
                s.sc += o.sc;
                s.cc += o.cc;
                if (o.failed) {
                    ++s.failed;
                    continue;
                }
                s.sliding += o.sliding;
                s.content_sliding += c.sliding;
                s.jitter += o.jitter;
                s.content_jitter += c.jitter;
                s.nll += o.nll;
            }
            if (s.pairs > 0) {
                for (double* v : {&s.sra, &s.content_accuracy, &s.sra_frames, &s.content_accuracy_frames, &s.sc, &s.cc}) *v /= s.pairs;
            }
            if (s.pairs > s.failed) {
                for (double* v : {&s.sliding, &s.content_sliding, &s.jitter, &s.content_jitter, &s.nll}) *v /= s.pairs - s.failed;
                s.sliding_ratio = s.content_sliding > 0 ? s.sliding / s.content_sliding : 0.0;
                s.jitter_ratio = s.content_jitter > 0 ? s.jitter / s.content_jitter : 0.0;
            }
            out.push_back(s);
        }
    }
    return out;
}

}  // namespace fs::eval
