// flowstyle-cli metric --model M.fsm --data PATH... --out OUT.fsm [--test-fraction F] [--exclude-style NAME] [--seed S] [--json]
// Fits the style metric of a library (core/style/style_metric.h: a linear map of style
// codes under which one style's clips lie together whatever they do, learnt from window
// co-occurrence, no labels) on the training split of the data and writes the model with it.
// The map's style space uses it where the model has one (embed --metric), and transfer's
// group analogy its style groups (their posture priors start from the model's). The weights and
// everything else in the file are copied unchanged; OUT is written atomically and may be M.
#include "app/cli/command.h"
#include "app/cli/library_fit.h"

#include "core/style/style_metric.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace fs::cli {
namespace {

struct Options {
    LibraryFitOptions fit;
    uint64_t seed = 0;
};

int run_metric(const Options& opt) {
    const LibraryFitOptions& o = opt.fit;
    const auto t0 = std::chrono::steady_clock::now();
    auto fit = load_library_fit(o);
    if (!fit) return fail(fit.error().str());
    auto library = style::style_metric_library(fit->model->model, fit->model->stats, fit->data);
    if (!library) return fail(library.error().str());
    // The style groups' posture priors start from the model's prior where it has one.
    const flow::PosturePrior* base = fit->contents.posture_prior.empty() ? nullptr : &fit->contents.posture_prior;
    auto metric = style::fit_style_metric(*library, opt.seed, base);
    if (!metric) return fail("metric: the data's training split: " + metric.error().message);
    flow::ModelFileContents& contents = fit->contents;
    contents.style_metric = std::move(metric).value();
    if (Status st = write_library_fit(o, contents); !st) return fail(st.error().str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const flow::StyleMetric& m = contents.style_metric;
    if (o.json) {
        std::cout << nlohmann::json{{"model", o.model_path}, {"out", o.out_path}, {"clips", m.clips}, {"untied_clips", m.untied_clips},
                                    {"groups", m.groups}, {"dims", m.dims}, {"library_clips", library->size()},
                                    {"group_priors", m.has_groups()}, {"group_prior_base", base ? "the model's posture prior" : "the clips' pooled fit"},
                                    {"skipped", fit->data.skipped}, {"seconds", seconds}}
                         .dump()
                  << "\n";
    } else {
        std::printf("wrote %s: %s with the style metric of %lld travelling training-split clips: %d groups, %lld clips tied to no other, "
                    "%d dimensions (%.1f s)\n",
                    o.out_path.c_str(), o.model_path.c_str(), static_cast<long long>(m.clips), m.groups, static_cast<long long>(m.untied_clips),
                    m.dims, seconds);
    }
    return 0;
}

void declare_metric(CLI::App& app, Options& o) {
    declare_library_fit(app, o.fit, "the metric");
    app.add_option("--seed", o.seed, "seed of the clusterings")->capture_default_str();
}

const Register reg(command<Options>("metric", "fit a library's style metric (the map's style space) and store it in a model file",
                                    declare_metric, run_metric));

}  // namespace
}  // namespace fs::cli
