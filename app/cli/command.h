// flowstyle-cli subcommands register themselves here; main() builds one CLI11 app from
// them. A two-word name ("bench bvh") is a member of a group ("bench").
//
// A command declares its arguments and options on its own CLI::App (types, ranges,
// required ones): `--help` and every usage error come from those declarations. What
// cannot be declared (options that exclude each other, a value that needs a file) the
// command checks when it runs and reports with usage_error().
//
// Exit status: 0 done, 1 the job failed (the message names the file), 2 a usage error,
// 3 an internal error, 130 interrupted (train).
#pragma once

#include "app/common/validators.h"
#include "core/style/style_adaptation.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fs::cli {

// What runs once the command line parsed; returns the exit status.
using Runner = std::function<int()>;

struct Command {
    std::string name;      // "info", "bench bvh", ...
    std::string summary;   // one line: what it does
    // Declares the arguments on the command's app (options bound to state the runner
    // owns) and returns the runner.
    std::function<Runner(CLI::App&)> declare;
};

std::vector<Command>& registry();

struct Register {
    explicit Register(Command c) { registry().push_back(std::move(c)); }
};

// The usual shape of a command: `declare` binds the arguments to an Options the command
// owns; `run` gets it once they parsed.
template <class Options>
Command command(std::string name, std::string summary, void (*declare)(CLI::App&, Options&), int (*run)(const Options&)) {
    return {std::move(name), std::move(summary), [declare, run](CLI::App& app) -> Runner {
                auto options = std::make_shared<Options>();
                declare(app, *options);
                return [options, run] { return run(*options); };
            }};
}

// "flowstyle-cli: <message>" on stderr; returns `status` (1: the job failed).
int fail(const std::string& message, int status = 1);
// The same for a command line that cannot run: status 2.
int usage_error(const std::string& message);

// Validators (number_in, integer_in, unsigned_integer): app/common/validators.h.

// Options several commands share, declared with one wording.
CLI::Option* add_out(CLI::App& app, std::string& out, const std::string& what);   // --out, required
CLI::Option* add_threads(CLI::App& app, int& threads, int max = 256);              // --threads N, default as bound
CLI::Option* add_json(CLI::App& app, bool& json, const std::string& what = "the report as JSON on stdout");
CLI::Option* add_seed(CLI::App& app, uint64_t& seed, const std::string& what);    // --seed S >= 0
// --analogy-groups auto|off (transfer, eval): auto = the group analogy (core/style/
// posture_prior.h) when the model's style metric carries group priors, off = the plain one.
CLI::Option* add_analogy_groups(CLI::App& app, std::string& mode);

// --adapt-steps, --adapt-batch, --adapt-lr, --adapt-tensors, --adapt-mirror, --adapt-rank,
// --adapt-neutral: the style
// adaptation of transfer and eval (core/style/style_adaptation.h), defaults as bound.
struct AdaptArgs {
    style::AdaptOptions options;
    std::string tensors = "all";
    style::AdaptOptions resolved() const;   // options with tensors parsed
    static AdaptArgs recommended();         // kRecommendedAdaptSteps, the other defaults
    nlohmann::json to_json() const;
};
void add_adapt_options(CLI::App& app, AdaptArgs& args);

}  // namespace fs::cli
