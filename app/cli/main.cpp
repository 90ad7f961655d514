// flowstyle-cli: the command-line front end over core. Each subcommand lives in its own
// cmd_*.cpp and registers itself; this file only dispatches.
#include "app/cli/command.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace fs::cli {

std::vector<Command>& registry() {
    static std::vector<Command> commands;
    return commands;
}

bool Args::has(const std::string& name) const {
    return std::find(args_.begin(), args_.end(), "--" + name) != args_.end();
}

bool Args::flag(const std::string& name) {
    bool found = false;
    for (size_t i = 0; i < args_.size(); ++i)
        if (args_[i] == "--" + name) used_[i] = found = true;
    return found;
}

std::string Args::value(const std::string& name, const std::string& fallback) {
    for (size_t i = 0; i < args_.size(); ++i) {
        if (args_[i] != "--" + name) continue;
        used_[i] = true;
        if (i + 1 >= args_.size() || (args_[i + 1].rfind("--", 0) == 0 && args_[i + 1].size() > 2)) {
            error = "--" + name + " needs a value";
            return fallback;
        }
        used_[i + 1] = true;
        return args_[i + 1];
    }
    return fallback;
}

std::vector<std::string> Args::values(const std::string& name) {
    std::vector<std::string> out;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (args_[i] != "--" + name) continue;
        used_[i] = true;
        for (size_t j = i + 1; j < args_.size() && args_[j].rfind("--", 0) != 0; ++j) {
            used_[j] = true;
            out.push_back(args_[j]);
        }
    }
    return out;
}

std::vector<std::string> Args::positional() {
    std::vector<std::string> out;
    for (size_t i = 0; i < args_.size(); ++i)
        if (!used_[i]) out.push_back(args_[i]);
    return out;
}

int fail(const std::string& message, int status) {
    std::fprintf(stderr, "flowstyle-cli: %s\n", message.c_str());
    return status;
}

static void usage() {
    std::printf("usage: flowstyle-cli COMMAND [ARGS]\n\ncommands:\n");
    auto cmds = registry();
    std::sort(cmds.begin(), cmds.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
    for (const auto& c : cmds) std::printf("  %-12s %s\n      %s\n", c.name.c_str(), c.usage.c_str(), c.summary.c_str());
}

}  // namespace fs::cli

int main(int argc, char** argv) {
    using namespace fs::cli;
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        usage();
        return args.empty() ? 2 : 0;
    }
    const Command* chosen = nullptr;
    size_t words = 0;
    for (const auto& c : registry()) {
        if (args.size() >= 2 && c.name == args[0] + " " + args[1]) { chosen = &c; words = 2; break; }
    }
    if (!chosen)
        for (const auto& c : registry())
            if (c.name == args[0]) { chosen = &c; words = 1; break; }
    if (!chosen) {
        std::fprintf(stderr, "flowstyle-cli: unknown command '%s'\n\n", args[0].c_str());
        usage();
        return 2;
    }
    std::vector<std::string> rest(args.begin() + static_cast<long>(words), args.end());
    if (std::find(rest.begin(), rest.end(), "--help") != rest.end()) {
        std::printf("usage: flowstyle-cli %s %s\n%s\n", chosen->name.c_str(), chosen->usage.c_str(), chosen->summary.c_str());
        return 0;
    }
    try {
        return chosen->run(rest);
    } catch (const std::exception& e) {
        return fail(std::string("internal error: ") + e.what(), 3);
    }
}
