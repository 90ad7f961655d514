// flowstyle-cli subcommands register themselves here; main() dispatches by name.
// A two-word name ("bench bvh") is matched before a one-word one.
#pragma once

#include <string>
#include <vector>

namespace fs::cli {

struct Command {
    std::string name;       // "info", "bench bvh", ...
    std::string usage;      // one line: arguments
    std::string summary;    // one line: what it does
    int (*run)(const std::vector<std::string>& args);   // args after the name; returns exit status
};

std::vector<Command>& registry();

struct Register {
    explicit Register(Command c) { registry().push_back(std::move(c)); }
};

// Tiny argument reader: positional arguments, --flag, --key value.
class Args {
public:
    explicit Args(const std::vector<std::string>& args) : args_(args), used_(args.size(), false) {}
    bool flag(const std::string& name);                                   // --name present?
    std::string value(const std::string& name, const std::string& fallback = "");   // --name V
    std::vector<std::string> values(const std::string& name);            // --name V1 V2 ... (up to next --)
    std::vector<std::string> positional();                                // everything not consumed
    bool has(const std::string& name) const;
    std::string error;                                                    // set when a --key lacks its value
private:
    const std::vector<std::string>& args_;
    std::vector<bool> used_;
};

// "flowstyle-cli: <message>" on stderr; returns 1 (or `status`).
int fail(const std::string& message, int status = 1);

}  // namespace fs::cli
