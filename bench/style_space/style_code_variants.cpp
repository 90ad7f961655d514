// Which style code separates styles best? Silhouette (and Calinski-Harabasz) by style
// label of candidate per-clip codes on the held-out Bandai locomotion clips, against raw
// posture statistics. Held out = the features split (is_test_clip(path, 0.1), the split the
// shipped model was trained with); locomotion = dataset-2 walk, run, walk-turn-left/right.
//
//   g++ -O2 -mavx2 -mfma -std=c++20 -I. -I/usr/include/eigen3 bench/style_space/style_code_variants.cpp \
//       build/core/libfs_style.a build/core/libfs_train.a build/core/libfs_analysis.a build/core/libfs_features.a build/core/libfs_rig.a \
//       build/core/libfs_motion.a build/core/libfs_flow.a build/core/libfs_common.a -pthread -o /tmp/style_code_variants
//   /tmp/style_code_variants assets/models/flowstyle.fsm ../shared/data/bandai/dataset-2 [--all] [--codes-out DIR]
//                            [--latents-out DIR]
//
// --all uses every locomotion clip instead of the held-out ones (the model saw the rest).
// --codes-out writes each variant's codes (float32 (clips, D)) and labels.json for
// checking the scores with scikit-learn; --latents-out each clip's latents z (L, 63), log p
// (L,) and standardized poses (N, 63) as clipNNN_{z,logp,x}.npy, for trying other codes.
// Prints one JSON line per variant: {"code", "dim", "clips", "silhouette", "chi",
// "silhouette_zscored" (each column standardized over the clips first), "per_content"}.
#include "core/analysis/cluster_scores.h"
#include "core/common/npy.h"
#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/features/pose_features.h"
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/style/style_adaptation.h"
#include "core/style/style_code.h"
#include "core/style/style_transfer.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace fs;

namespace {

using Code = std::vector<float>;

// Per-dimension mean, std (population) of a T x D sequence, appended to out.
void moments(const std::vector<float>& seq, int t, int d, Code& out, bool mean = true, bool sd = true) {
    for (int c = 0; c < d; ++c) {
        double m = 0, q = 0;
        for (int i = 0; i < t; ++i) m += seq[static_cast<size_t>(i) * d + c];
        m /= t;
        for (int i = 0; i < t; ++i) q += std::pow(seq[static_cast<size_t>(i) * d + c] - m, 2);
        if (mean) out.push_back(static_cast<float>(m));
        if (sd) out.push_back(static_cast<float>(std::sqrt(q / t)));
    }
}

// Reorders [m0, s0, m1, s1, ...] into [m..., s...] is irrelevant to Euclidean scores, so
// the variants below append in whatever order is convenient.
std::vector<float> diff(const std::vector<float>& seq, int t, int d) {
    std::vector<float> out(static_cast<size_t>(std::max(0, t - 1)) * d);
    for (int i = 0; i + 1 < t; ++i)
        for (int c = 0; c < d; ++c)
            out[static_cast<size_t>(i) * d + c] = seq[static_cast<size_t>(i + 1) * d + c] - seq[static_cast<size_t>(i) * d + c];
    return out;
}

Code abs_mean(const std::vector<float>& seq, int t, int d) {
    Code out(static_cast<size_t>(d), 0.0f);
    for (int i = 0; i < t; ++i)
        for (int c = 0; c < d; ++c) out[static_cast<size_t>(c)] += std::abs(seq[static_cast<size_t>(i) * d + c]) / t;
    return out;
}

std::vector<float> zscored(const std::vector<float>& x, int n, int d) {
    std::vector<float> out = x;
    for (int c = 0; c < d; ++c) {
        double m = 0, q = 0;
        for (int i = 0; i < n; ++i) m += x[static_cast<size_t>(i) * d + c];
        m /= n;
        for (int i = 0; i < n; ++i) q += std::pow(x[static_cast<size_t>(i) * d + c] - m, 2);
        const double s = std::sqrt(q / n);
        for (int i = 0; i < n; ++i)
            out[static_cast<size_t>(i) * d + c] = s > 1e-12 ? static_cast<float>((x[static_cast<size_t>(i) * d + c] - m) / s) : 0.0f;
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s MODEL.fsm DATASET2_DIR [--all] [--codes-out DIR]\n", argv[0]);
        return 2;
    }
    bool all = false;
    std::string codes_out, latents_out;
    for (int i = 3; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--all") all = true;
        else if (a == "--codes-out" && i + 1 < argc) codes_out = argv[++i];
        else if (a == "--latents-out" && i + 1 < argc) latents_out = argv[++i];
        else { std::fprintf(stderr, "unknown argument %s\n", a.c_str()); return 2; }
    }
    auto loaded = flow::load_model(argv[1]);
    if (!loaded) { std::fprintf(stderr, "%s\n", loaded.error().str().c_str()); return 1; }
    ThreadPool pool(2);
    loaded->model.set_thread_pool(&pool);
    auto files = find_bvh_files({argv[2]});
    if (!files) { std::fprintf(stderr, "%s\n", files.error().str().c_str()); return 1; }

    const std::vector<std::string> contents = {"walk", "run", "walk-turn-left", "walk-turn-right"};
    std::map<std::string, std::vector<Code>> variants;   // name -> per clip
    std::vector<std::string> styles, content_of, paths;
    for (const auto& f : *files) {
        const ClipLabel label = parse_label(f);
        if (!label.labeled() || std::find(contents.begin(), contents.end(), label.content) == contents.end()) continue;
        if (!all && !is_test_clip(f, 0.1)) continue;
        auto clip = read_bvh(f);
        if (!clip) continue;
        auto canon = to_canonical(*clip);
        if (!canon) continue;
        auto enc = style::encode_style(loaded->model, loaded->stats, *canon);
        if (!enc || enc->frames < 2) continue;
        const int L = enc->frames, D = kPoseDim;
        const std::vector<float>& z = enc->z;
        const std::vector<float> dz = diff(z, L, D);

        Code c = style::style_code(*enc);
        variants["own_context_mean_std"].push_back(c);
        Code m, s;
        moments(z, L, D, m, true, false);
        moments(z, L, D, s, false, true);
        variants["own_context_mean"].push_back(m);
        variants["own_context_std"].push_back(s);
        Code c3 = c;
        const Code adz = abs_mean(dz, L - 1, D);
        c3.insert(c3.end(), adz.begin(), adz.end());
        variants["own_context_mean_std_absdz"].push_back(c3);
        Code c4 = c;
        moments(dz, L - 1, D, c4, false, true);
        variants["own_context_mean_std_stddz"].push_back(c4);
        // Robust alternative: the latents of the clip's own typical frames, clipped at |z| <= 3.
        std::vector<float> zc = z;
        for (float& v : zc) v = std::max(-3.0f, std::min(3.0f, v));
        Code c5;
        moments(zc, L, D, c5);
        variants["own_context_mean_std_clipped3"].push_back(c5);
        Code c6 = c;
        double lp = 0;
        for (float v : enc->log_p) lp += v;
        c6.push_back(static_cast<float>(lp / L / D));
        variants["own_context_mean_std_logp"].push_back(c6);

        // Baselines: posture statistics of the facing-frame pose features.
        PoseFeatures feat = compute_features(*canon);
        std::vector<float> ps = feat.poses, cs = feat.controls;
        loaded->stats.standardize(ps.data(), cs.data(), feat.num_frames);

        // The neutral-context latents (style::encode_neutral): the code embed_clip uses.
        {
            auto neutral = style::encode_neutral(loaded->model, loaded->stats, *canon);
            if (!neutral) { std::fprintf(stderr, "%s: %s\n", f.c_str(), neutral.error().str().c_str()); return 1; }
            const std::vector<float>& z0 = neutral->z;
            const int L0 = neutral->frames;
            variants["neutral_context_mean_std (embed_clip)"].push_back(style::style_code(*neutral));
            Code m0, s0;
            moments(z0, L0, D, m0, true, false);
            moments(z0, L0, D, s0, false, true);
            variants["neutral_context_mean"].push_back(m0);
            variants["neutral_context_std"].push_back(s0);
            Code c7 = style::style_code(*neutral);
            const Code adz0 = abs_mean(diff(z0, L0, D), L0 - 1, D);
            c7.insert(c7.end(), adz0.begin(), adz0.end());
            variants["neutral_context_mean_std_absdz"].push_back(c7);
            Code c8 = style::style_code(*neutral);
            c8.insert(c8.end(), m.begin(), m.end());
            variants["neutral_context_mean_std_plus_own_mean"].push_back(c8);
            if (!latents_out.empty()) {
                std::filesystem::create_directories(latents_out);
                char stem[32];
                std::snprintf(stem, sizeof stem, "/clip%03zu_", styles.size());
                (void)write_npy(latents_out + stem + "z0.npy", {L0, D}, z0.data());
            }
        }
        // Fisher vectors (Jaakkola & Haussler 1999): the gradient of the clip's mean NLL
        // over all its windows (own context) with respect to a set of the model's tensors,
        // what the model would have to change to fit the clip. The controls explain the
        // content, so the hope is that the gradient is mostly style. Scored z-scored too
        // (the diagonal Fisher information over the clips).
        {
            const int len = loaded->model.config().frames_per_sample();
            const int windows = feat.num_frames - len + 1;
            if (windows >= 1) {
                std::vector<float> wp(static_cast<size_t>(windows) * len * D), wc(static_cast<size_t>(windows) * len * kControlDim);
                for (int w = 0; w < windows; ++w) {
                    std::copy_n(ps.data() + static_cast<size_t>(w) * D, static_cast<size_t>(len) * D, wp.data() + static_cast<size_t>(w) * len * D);
                    std::copy_n(cs.data() + static_cast<size_t>(w) * kControlDim, static_cast<size_t>(len) * kControlDim,
                                wc.data() + static_cast<size_t>(w) * len * kControlDim);
                }
                loaded->model.zero_grad();
                (void)loaded->model.nll({windows, len, wp.data(), wc.data(), 0}, true);
                Code g_bias, g_all, g_head, g_actnorm;
                for (const flow::Parameter* p : loaded->model.parameters()) {
                    if (!p->trainable) continue;
                    g_all.insert(g_all.end(), p->grad.begin(), p->grad.end());
                    if (style::is_adapted(p->name, style::AdaptedTensors::biases)) g_bias.insert(g_bias.end(), p->grad.begin(), p->grad.end());
                    if (p->name.find("head") != std::string::npos) g_head.insert(g_head.end(), p->grad.begin(), p->grad.end());
                    if (p->name.find("actnorm") != std::string::npos) g_actnorm.insert(g_actnorm.end(), p->grad.begin(), p->grad.end());
                }
                loaded->model.zero_grad();
                variants["fisher_biases"].push_back(g_bias);
                variants["fisher_all"].push_back(g_all);
                variants["fisher_heads"].push_back(g_head);
                variants["fisher_actnorm"].push_back(g_actnorm);
            }
        }
        Code raw;
        moments(feat.poses, feat.num_frames, D, raw);
        variants["baseline_posture_mean_std_metres"].push_back(raw);
        Code st;
        moments(ps, feat.num_frames, D, st);
        variants["baseline_posture_mean_std_standardized"].push_back(st);
        Code stv = st;
        const std::vector<float> dps = diff(ps, feat.num_frames, D);
        const Code adps = abs_mean(dps, feat.num_frames - 1, D);
        stv.insert(stv.end(), adps.begin(), adps.end());
        variants["baseline_posture_mean_std_absdx_standardized"].push_back(stv);

        if (!latents_out.empty()) {
            std::filesystem::create_directories(latents_out);
            char stem[32];
            std::snprintf(stem, sizeof stem, "/clip%03zu_", styles.size());
            (void)write_npy(latents_out + stem + "z.npy", {L, D}, z.data());
            (void)write_npy(latents_out + stem + "logp.npy", {L}, enc->log_p.data());
            (void)write_npy(latents_out + stem + "x.npy", {feat.num_frames, D}, ps.data());
        }
        styles.push_back(label.style);
        content_of.push_back(label.content);
        paths.push_back(f);
    }
    const int n = static_cast<int>(styles.size());
    std::map<std::string, int> ids;
    for (const auto& s : styles) ids.emplace(s, static_cast<int>(ids.size()));
    std::vector<int> labels;
    for (const auto& s : styles) labels.push_back(ids[s]);
    std::fprintf(stderr, "%d clips (%s), %zu styles\n", n, all ? "all locomotion" : "held-out locomotion", ids.size());

    for (const std::string& dir : {codes_out, latents_out}) {
        if (dir.empty()) continue;
        std::filesystem::create_directories(dir);
        nlohmann::json lj;
        lj["paths"] = paths;
        lj["styles"] = styles;
        lj["contents"] = content_of;
        std::ofstream(dir + "/labels.json") << lj.dump(1);
    }
    for (auto& [name, codes] : variants) {
        const int d = static_cast<int>(codes[0].size());
        std::vector<float> x;
        for (const auto& c : codes) x.insert(x.end(), c.begin(), c.end());
        nlohmann::json j;
        j["code"] = name;
        j["dim"] = d;
        j["clips"] = n;
        j["silhouette"] = analysis::silhouette(x.data(), n, d, labels);
        j["chi"] = analysis::calinski_harabasz(x.data(), n, d, labels);
        const std::vector<float> xz = zscored(x, n, d);
        j["silhouette_zscored"] = analysis::silhouette(xz.data(), n, d, labels);
        nlohmann::json per;
        for (const auto& ct : contents) {   // within one content type
            std::vector<float> sub;
            std::vector<int> sl;
            for (int i = 0; i < n; ++i)
                if (content_of[static_cast<size_t>(i)] == ct) {
                    sub.insert(sub.end(), codes[static_cast<size_t>(i)].begin(), codes[static_cast<size_t>(i)].end());
                    sl.push_back(labels[static_cast<size_t>(i)]);
                }
            const double s = analysis::silhouette(sub.data(), static_cast<int>(sl.size()), d, sl);
            per[ct] = {{"clips", sl.size()}, {"silhouette", std::isnan(s) ? nlohmann::json(nullptr) : nlohmann::json(s)}};
        }
        j["per_content"] = per;
        std::printf("%s\n", j.dump().c_str());
        if (!codes_out.empty()) {
            std::string file = name;
            for (char& ch : file) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
            (void)write_npy(codes_out + "/" + file + ".npy", {n, d}, x.data());
        }
    }
    return 0;
}
