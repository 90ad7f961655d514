// flowstyle-cli prior --model M.fsm --data PATH... --out OUT.fsm [--test-fraction F] [--json]
// Fits the posture prior of a library (core/style/posture_prior.h: its clips' expected
// posture statistics given their root motion, no labels) on the training split of the
// data (the features split: is_test_clip(path, F)) and writes the model with it, as
// `train` stores it. Why a command of its own: a model trained before format version 3,
// or a user's own library, whose posture the transfer's analogy should read. The weights
// and everything else in the file are copied unchanged; OUT is written atomically and may
// be M itself.
#include "app/cli/command.h"
#include "app/cli/default_model.h"

#include "core/common/atomic_file.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/style/posture_prior.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace fs::cli {
namespace {

struct Options {
    std::string model_path = default_model_path(), out_path;
    std::vector<std::string> data_paths;
    double test_fraction = 0.1;
    int threads = 2;
    bool json = false;
};

int run_prior(const Options& o) {
    auto bytes = read_file(o.model_path);
    if (!bytes) return fail(in_file(bytes.error(), o.model_path).str());
    auto contents = flow::decode_model_file(*bytes, o.model_path);
    if (!contents) return fail(contents.error().str());
    if (auto loaded = flow::model_from_contents(*contents, o.model_path); !loaded) return fail(loaded.error().str());
    DatasetOptions dopt;
    dopt.test_fraction = o.test_fraction;
    dopt.threads = o.threads;
    auto data = build_dataset(o.data_paths, dopt);
    if (!data) return fail(data.error().str());
    auto prior = style::fit_posture_prior(*data);
    if (!prior) return fail("prior: the data's training split: " + prior.error().message);
    contents->posture_prior = std::move(prior).value();
    if (Status st = write_file_atomic(o.out_path, flow::encode_model_file(*contents)); !st) return fail(st.error().str());
    if (o.json) {
        std::cout << nlohmann::json{{"model", o.model_path}, {"out", o.out_path}, {"clips", contents->posture_prior.clips},
                                    {"skipped", data->skipped}}
                         .dump()
                  << "\n";
    } else {
        std::printf("wrote %s: %s with the posture prior of %lld training-split clips (%zu files skipped)\n", o.out_path.c_str(),
                    o.model_path.c_str(), static_cast<long long>(contents->posture_prior.clips), data->skipped.size());
    }
    return 0;
}

void declare_prior(CLI::App& app, Options& o) {
    app.add_option("--model", o.model_path, "M.fsm")->capture_default_str();
    app.add_option("--data", o.data_paths, "BVH files or folders: the library")->required();
    add_out(app, o.out_path, "OUT.fsm: the model with the prior (atomic; may be M)");
    app.add_option("--test-fraction", o.test_fraction, "held-out fraction left out of the fit (by a hash of the name)")
        ->check(number_in(0, 1, false, true))
        ->capture_default_str();
    add_threads(app, o.threads, 64);
    add_json(app, o.json);
}

const Register reg(command<Options>("prior", "fit a library's posture prior (the transfer's posture analogy) and store it in a model file",
                                    declare_prior, run_prior));

}  // namespace
}  // namespace fs::cli
