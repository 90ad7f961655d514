// flowstyle-cli tsne codes.npy --out xy.npy [--perplexity P] [--seed S] [--init pca|random]
//                   [--iterations N] [--theta T] [--threads N] [--json]
// t-SNE map of a codes file (core/analysis/tsne.h): float32 (N, 2), row i for code i.
// Deterministic: the same input and options give the same bytes, for any --threads. The
// seed draws the random initialisation (--init random); the default PCA initialisation
// does not use it. A perplexity above (N - 1) / 3 is lowered to it (said on stderr).
// A codes file of the wrong dtype or shape is an error naming it, and nothing is written.
#include "app/cli/command.h"
#include "app/cli/inputs.h"

#include "core/analysis/tsne.h"
#include "core/common/npy.h"
#include "core/common/thread_pool.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace fs::cli {
namespace {

struct Options {
    std::string codes_path, out_path, init = "pca";
    uint64_t seed = 0;
    int iterations = 1000, threads = 2;
    bool json = false;
    analysis::TsneOptions tsne;
};

int run_tsne(const Options& o) {
    const std::string& out_path = o.out_path;
    const std::string& init = o.init;
    const bool json = o.json;
    const uint64_t seed = o.seed;
    const int threads = o.threads;
    analysis::TsneOptions opt = o.tsne;
    opt.seed = seed;
    opt.iterations = o.iterations;
    opt.exaggeration_iterations = std::min(opt.exaggeration_iterations, opt.iterations);
    opt.pca_init = init == "pca";

    const std::string& codes_path = o.codes_path;
    auto codes = read_codes(codes_path, 2);
    if (!codes) return fail(codes.error().str());
    ThreadPool pool(threads);
    opt.pool = &pool;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = analysis::tsne(codes->values.data(), codes->rows, codes->dim, opt);
    if (!r) return fail(file_error(codes_path, r.error().message).str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r->perplexity < opt.perplexity)
        std::fprintf(stderr, "flowstyle-cli: tsne: perplexity %g is too large for %d codes, using %g\n", opt.perplexity, codes->rows,
                     r->perplexity);
    if (Status st = write_npy(out_path, {codes->rows, 2}, r->y.data()); !st) return fail(st.error().str());

    if (json) {
        nlohmann::json j;
        j["codes"] = codes_path;
        j["out"] = out_path;
        j["n"] = codes->rows;
        j["dim"] = codes->dim;
        j["perplexity"] = r->perplexity;
        j["learning_rate"] = r->learning_rate;
        j["method"] = r->exact ? "exact" : "barnes_hut";
        j["theta"] = opt.theta;
        j["init"] = init;
        j["seed"] = seed;
        j["iterations"] = r->iterations;
        j["kl_divergence"] = r->kl;
        j["kl_history"] = r->kl_history;
        j["threads"] = threads;
        j["seconds"] = seconds;
        std::cout << j.dump() << "\n";
    } else {
        std::printf("t-SNE  %d codes x %d, perplexity %g, %s, %d iterations: KL %.4f (%.2f s)\n", codes->rows, codes->dim,
                    r->perplexity, r->exact ? "exact" : "Barnes-Hut", r->iterations, r->kl, seconds);
        std::printf("wrote  %s\n", out_path.c_str());
    }
    return 0;
}

void declare_tsne(CLI::App& app, Options& o) {
    app.add_option("codes.npy", o.codes_path, "codes: float32 (N, D)")->required();
    add_out(app, o.out_path, "xy.npy: float32 (N, 2)");
    app.add_option("--perplexity", o.tsne.perplexity, "lowered to (N - 1) / 3 when larger")
        ->check(number_in(1e-6, 1e6))->capture_default_str();
    add_seed(app, o.seed, "seed of --init random");
    app.add_option("--init", o.init, "initialisation")->check(CLI::IsMember({"pca", "random"}))->capture_default_str();
    app.add_option("--iterations", o.iterations, "gradient steps")->check(integer_in(1, 1000000))->capture_default_str();
    app.add_option("--theta", o.tsne.theta, "Barnes-Hut accuracy (0: exact)")->check(number_in(0, 10))->capture_default_str();
    add_threads(app, o.threads);   // the result does not depend on them
    add_json(app, o.json, "the summary as JSON on stdout");
}

const Register reg(command<Options>("tsne", "t-SNE map (N, 2) of a codes file, Barnes-Hut (exact below 200 codes), deterministic", declare_tsne, run_tsne));

}  // namespace
}  // namespace fs::cli
