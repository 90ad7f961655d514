// flowstyle-cli prior --model M.fsm --data PATH... --out OUT.fsm [--test-fraction F] [--json]
// Fits the posture prior of a library (core/style/posture_prior.h: its clips' expected
// posture statistics given their root motion, no labels) on the training split of the
// data (the features split: is_test_clip(path, F)) and writes the model with it, as
// `train` stores it. Why a command of its own: a model trained before format version 3,
// or a user's own library, whose posture the transfer's analogy should read. The weights
// and everything else in the file are copied unchanged; OUT is written atomically and may
// be M itself.
#include "app/cli/command.h"
#include "app/cli/library_fit.h"

#include "core/style/posture_prior.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace fs::cli {
namespace {

int run_prior(const LibraryFitOptions& o) {
    auto fit = load_library_fit(o);
    if (!fit) return fail(fit.error().str());
    auto prior = style::fit_posture_prior(fit->data);
    if (!prior) return fail("prior: the data's training split: " + prior.error().message);
    flow::ModelFileContents& contents = fit->contents;
    contents.posture_prior = std::move(prior).value();
    if (Status st = write_library_fit(o, contents); !st) return fail(st.error().str());
    if (o.json) {
        std::cout << nlohmann::json{{"model", o.model_path}, {"out", o.out_path}, {"clips", contents.posture_prior.clips},
                                    {"skipped", fit->data.skipped}}
                         .dump()
                  << "\n";
    } else {
        std::printf("wrote %s: %s with the posture prior of %lld training-split clips (%zu files skipped)\n", o.out_path.c_str(),
                    o.model_path.c_str(), static_cast<long long>(contents.posture_prior.clips), fit->data.skipped.size());
    }
    return 0;
}

void declare_prior(CLI::App& app, LibraryFitOptions& o) { declare_library_fit(app, o, "the prior"); }

const Register reg(command<LibraryFitOptions>("prior", "fit a library's posture prior (the transfer's posture analogy) and store it in a model file",
                                              declare_prior, run_prior));

}  // namespace
}  // namespace fs::cli
