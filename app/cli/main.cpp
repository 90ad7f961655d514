// flowstyle-cli: the command-line front end over core. Each subcommand lives in its own
// cmd_*.cpp and registers itself (app/cli/command.h); this file builds the CLI11 app
// from them, parses, reports usage errors in one format and runs the chosen command.
#include "app/cli/command.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

namespace fs::cli {

std::vector<Command>& registry() {
    static std::vector<Command> commands;
    return commands;
}

int fail(const std::string& message, int status) {
    std::fprintf(stderr, "flowstyle-cli: %s\n", message.c_str());
    return status;
}

int usage_error(const std::string& message) { return fail(message, 2); }

namespace {

// The chosen command: the deepest subcommand the parser entered (for help and hints).
const CLI::App* chosen(const CLI::App& app) {
    for (const CLI::App* sub : app.get_subcommands())
        if (sub->parsed()) return chosen(*sub);
    return &app;
}

std::string path_of(const CLI::App* a) {
    std::string p;
    for (; a && a->get_parent(); a = a->get_parent()) p = a->get_name() + (p.empty() ? "" : " " + p);
    return p;
}

}  // namespace

CLI::Option* add_out(CLI::App& app, std::string& out, const std::string& what) {
    return app.add_option("--out", out, what)->required();
}

CLI::Option* add_threads(CLI::App& app, int& threads, int max) {
    return app.add_option("--threads", threads, "worker threads")->check(integer_in(1, max))->capture_default_str();
}

CLI::Option* add_json(CLI::App& app, bool& json, const std::string& what) { return app.add_flag("--json", json, what); }

CLI::Option* add_seed(CLI::App& app, uint64_t& seed, const std::string& what) {
    return app.add_option("--seed", seed, what)->check(unsigned_integer())->capture_default_str();
}

CLI::Option* add_analogy_groups(CLI::App& app, std::string& mode) {
    return app.add_option("--analogy-groups", mode,
                          "the analogy's style change: auto = between the style groups of the model's metric at the content's own root "
                          "motion, where the metric has them; off = S's difference from the library prior")
        ->check(CLI::IsMember({"auto", "off"}))->capture_default_str();
}

style::AdaptOptions AdaptArgs::resolved() const {
    style::AdaptOptions o = options;
    style::adapted_tensors_from_name(tensors, o.tensors);   // the option admits only the names
    return o;
}

AdaptArgs AdaptArgs::recommended() {
    AdaptArgs a;
    a.options.steps = style::kRecommendedAdaptSteps;
    return a;
}

nlohmann::json AdaptArgs::to_json() const {
    return {{"steps", options.steps}, {"batch", options.batch}, {"lr", options.lr}, {"tensors", tensors}, {"mirror", options.mirror}, {"rank", options.rank}, {"neutral_reference", options.neutral_reference}};
}

void add_adapt_options(CLI::App& app, AdaptArgs& a) {
    app.add_option("--adapt-steps", a.options.steps, "fine-tune a copy of the model on the style clip(s) for N Adam steps (0: off)")
        ->check(integer_in(0, style::kMaxAdaptSteps))->capture_default_str();
    app.add_option("--adapt-batch", a.options.batch, "windows per adaptation step")->check(integer_in(1, 1 << 16))->capture_default_str();
    app.add_option("--adapt-lr", a.options.lr, "the adaptation's learning rate")->check(number_in(0, 1, true, true))->capture_default_str();
    app.add_option("--adapt-tensors", a.tensors, "what adaptation changes: all|biases")
        ->check(CLI::IsMember({"all", "biases"}))->capture_default_str();
    app.add_flag("--adapt-mirror,!--no-adapt-mirror", a.options.mirror, "adapt on the style clip and its left-right mirror image")
        ->capture_default_str();
    app.add_option("--adapt-rank", a.options.rank, "low-rank adaptation: each weight matrix changes by a product of this rank (0: in full)")
        ->check(integer_in(0, 1 << 16))->capture_default_str();
    app.add_option("--adapt-neutral", a.options.neutral_reference,
                   "subtract this much of an adaptation to the base model's own rendition of the style clip (0: off)")
        ->check(number_in(0, 2))->capture_default_str();
}

}  // namespace fs::cli

int main(int argc, char** argv) {
    using namespace fs::cli;
    CLI::App app{"flowstyle-cli: restyle human motion with a normalizing flow (BVH in, BVH out)", "flowstyle-cli"};
    app.require_subcommand(1);
    app.footer("Run 'flowstyle-cli COMMAND --help' for a command's arguments and options.");
    app.get_formatter()->column_width(34);

    std::vector<Command> commands = registry();
    std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
    std::vector<std::pair<CLI::App*, Runner>> runners;
    std::map<std::string, CLI::App*> groups;
    for (const Command& c : commands) {
        CLI::App* parent = &app;
        std::string name = c.name;
        if (const size_t space = name.find(' '); space != std::string::npos) {
            const std::string group = name.substr(0, space);
            name = name.substr(space + 1);
            CLI::App*& g = groups[group];
            if (!g) {
                g = app.add_subcommand(group);
                g->footer("");
                g->require_subcommand(1);
            }
            parent = g;
        }
        CLI::App* sub = parent->add_subcommand(name, c.summary);
        sub->footer("");
        runners.emplace_back(sub, c.declare(*sub));
    }
    for (auto& [group, g] : groups) {
        std::string members;
        for (const CLI::App* m : g->get_subcommands([](const CLI::App*) { return true; }))
            members += (members.empty() ? "" : ", ") + group + " " + m->get_name();
        g->description(members);
    }
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) {
        std::cout << app.help();
        return 2;
    }
    if (args[0] == "help") {
        std::cout << app.help();
        return 0;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();   // the chosen command's, named in full
        return 0;
    } catch (const CLI::ParseError& e) {
        const CLI::App* at = chosen(app);
        const std::string where = path_of(at);
        // A first word that is no command (or a group member that does not exist).
        const size_t depth = where.empty() ? 0 : static_cast<size_t>(std::count(where.begin(), where.end(), ' ') + 1);
        if (depth < args.size() && at->get_require_subcommand_min() > 0 && args[depth].rfind('-', 0) != 0) {
            fail("unknown command '" + (where.empty() ? "" : where + " ") + args[depth] + "'");
            std::cerr << "\n" << app.help();
            return 2;
        }
        fail((where.empty() ? "" : where + ": ") + e.what());
        std::fprintf(stderr, "(flowstyle-cli %s%s--help lists the arguments)\n", where.c_str(), where.empty() ? "" : " ");
        return 2;
    }
    for (auto& [sub, run] : runners) {
        if (!sub->parsed()) continue;
        try {
            return run();
        } catch (const std::exception& e) {
            return fail(std::string("internal error: ") + e.what(), 3);
        }
    }
    return usage_error("no command given");
}
