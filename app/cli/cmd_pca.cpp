// flowstyle-cli pca codes.npy --out pca.json [--k K] [--scores S.npy] [--json]
// Principal axes of a codes file (core/analysis/pca.h), written as one JSON file
// (atomically):
//   {"format": "flowstyle-pca", "version": 1, "codes": path, "samples": N, "dim": D, "k": K,
//    "mean": [D], "components": [K][D] (unit rows, decreasing variance),
//    "explained_variance": [K], "explained_variance_ratio": [K], "total_variance": x,
//    "scores": [N][K] (each code's coordinates on the axes)}
// --scores also writes the scores as float32 (N, K) .npy. K defaults to min(N, D, 8).
// A codes file of the wrong dtype or shape is an error naming it, and nothing is written.
#include "app/cli/command.h"
#include "app/cli/inputs.h"

#include "core/analysis/pca.h"
#include "core/common/atomic_file.h"
#include "core/common/npy.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace fs::cli {
namespace {

struct Options {
    std::string codes_path, out_path, scores_path;
    int k = 8;
    bool json = false;
};

int run_pca(const Options& o) {
    const std::string& out_path = o.out_path;
    const std::string& scores_path = o.scores_path;
    const bool json = o.json;
    const int k = o.k;
    const std::string& codes_path = o.codes_path;
    auto codes = read_codes(codes_path, 2);
    if (!codes) return fail(codes.error().str());
    auto p = analysis::fit_pca(codes->values.data(), codes->rows, codes->dim, k);
    if (!p) return fail(file_error(codes_path, p.error().message).str());
    const std::vector<float> scores = analysis::pca_project(*p, codes->values.data(), codes->rows);

    nlohmann::json j;
    j["format"] = "flowstyle-pca";
    j["version"] = 1;
    j["codes"] = codes_path;
    j["samples"] = p->samples;
    j["dim"] = p->dim;
    j["k"] = p->k;
    j["mean"] = p->mean;
    nlohmann::json comps = nlohmann::json::array(), sc = nlohmann::json::array();
    for (int i = 0; i < p->k; ++i)
        comps.push_back(std::vector<float>(p->components.begin() + static_cast<ptrdiff_t>(i) * p->dim,
                                           p->components.begin() + static_cast<ptrdiff_t>(i + 1) * p->dim));
    for (int i = 0; i < p->samples; ++i)
        sc.push_back(std::vector<float>(scores.begin() + static_cast<ptrdiff_t>(i) * p->k, scores.begin() + static_cast<ptrdiff_t>(i + 1) * p->k));
    j["components"] = comps;
    j["explained_variance"] = p->explained_variance;
    j["explained_variance_ratio"] = p->explained_variance_ratio;
    j["total_variance"] = p->total_variance;
    j["scores"] = sc;
    if (Status st = write_file_atomic(out_path, j.dump() + "\n"); !st) return fail(st.error().str());
    if (!scores_path.empty())
        if (Status st = write_npy(scores_path, {p->samples, p->k}, scores.data()); !st) return fail(st.error().str());

    double cum = 0;
    for (double r : p->explained_variance_ratio) cum += r;
    if (json) {
        nlohmann::json s;
        s["codes"] = codes_path;
        s["out"] = out_path;
        s["samples"] = p->samples;
        s["dim"] = p->dim;
        s["k"] = p->k;
        s["explained_variance_ratio"] = p->explained_variance_ratio;
        s["cumulative_ratio"] = cum;
        std::cout << s.dump() << "\n";
    } else {
        std::printf("PCA    %d codes x %d: %d axes explain %.1f%% of the variance\n", p->samples, p->dim, p->k, 100 * cum);
        for (int i = 0; i < p->k; ++i) std::printf("  axis %d  %.1f%%\n", i + 1, 100 * p->explained_variance_ratio[static_cast<size_t>(i)]);
        std::printf("wrote  %s\n", out_path.c_str());
    }
    return 0;
}

void declare_pca(CLI::App& app, Options& o) {
    app.add_option("codes.npy", o.codes_path, "codes: float32 (N, D)")->required();
    add_out(app, o.out_path, "pca.json (atomic)");
    app.add_option("--k", o.k, "axes (at most min(N, D))")->check(integer_in(1, 65536))->capture_default_str();
    app.add_option("--scores", o.scores_path, "S.npy: the scores as float32 (N, K)");
    add_json(app, o.json, "the summary as JSON on stdout");
}

const Register reg(command<Options>("pca", "principal axes of a codes file (the GUI's latent sliders), as JSON", declare_pca, run_pca));

}  // namespace
}  // namespace fs::cli
