// flowstyle-cli bench bvh DIR [--json] [--repeats N]
// Reads every .bvh under DIR (recursively) N times and reports throughput. Two figures:
// "bvh_read" (read_bvh: file read from the page cache + parse) and "bvh_parse" (parse_bvh
// on text already in memory). min/median/max over the repeats; one JSON object per line.
// Wall-clock figures (mb_per_s, files_per_s) are the headline; mb_per_s_cpu divides by the
// process CPU time instead, which stays meaningful when other jobs share the cores.
#include "app/cli/command.h"

#include "core/motion/bvh.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs::cli {
namespace {

struct Stats {
    double min = 0, median = 0, max = 0;
};

Stats stats(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return {v.front(), v[v.size() / 2], v.back()};
}

void report(bool json, const char* what, const std::vector<double>& seconds, const std::vector<double>& cpu_seconds, size_t files,
            size_t bytes, size_t frames) {
    std::vector<double> mbps, fps;
    for (double s : seconds) {
        mbps.push_back(static_cast<double>(bytes) / 1e6 / s);
        fps.push_back(static_cast<double>(files) / s);
    }
    std::vector<double> cpu_mbps;
    for (double s : cpu_seconds) cpu_mbps.push_back(static_cast<double>(bytes) / 1e6 / std::max(s, 1e-9));
    Stats m = stats(mbps), f = stats(fps), t = stats(seconds), mc = stats(cpu_mbps);
    if (json) {
        std::printf(
            "{\"what\":\"%s\",\"mb_per_s\":%.1f,\"mb_per_s_min\":%.1f,\"mb_per_s_max\":%.1f,\"files_per_s\":%.1f,"
            "\"files_per_s_min\":%.1f,\"files_per_s_max\":%.1f,\"mb_per_s_cpu\":%.1f,\"seconds_median\":%.4f,\"repeats\":%zu,\"files\":%zu,"
            "\"bytes\":%zu,\"frames\":%zu}\n",
            what, m.median, m.min, m.max, f.median, f.min, f.max, mc.median, t.median, seconds.size(), files, bytes, frames);
    } else {
        std::printf("%-10s %8.1f MB/s (min %.1f, max %.1f, cpu %.1f)  %8.1f files/s  %zu files, %.1f MB, %zu frames, %zu repeats\n", what,
                    m.median, m.min, m.max, mc.median, f.median, files, static_cast<double>(bytes) / 1e6, frames, seconds.size());
    }
}

struct Options {
    std::string dir;
    int repeats = 5;
    bool json = false;
};

int run_bench_bvh(const Options& o) {
    const bool json = o.json;
    const int repeats = o.repeats;
    std::vector<std::string> paths;
    std::error_code ec;
    std::filesystem::recursive_directory_iterator it(o.dir, ec), end;
    if (ec) return fail(o.dir + ": " + ec.message());
    for (; it != end; it.increment(ec)) {
        if (ec) return fail(o.dir + ": " + ec.message());
        if (!it->is_regular_file()) continue;
        std::string ext = it->path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (ext == ".bvh") paths.push_back(it->path().string());
    }
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) return fail("no .bvh files under " + o.dir);

    // Load once: warms the page cache, counts bytes, and fails early on a bad file.
    std::vector<std::string> texts;
    size_t bytes = 0, frames = 0;
    for (const auto& p : paths) {
        std::ifstream in(p, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        texts.push_back(ss.str());
        bytes += texts.back().size();
        auto c = parse_bvh(texts.back(), p);
        if (!c) return fail(c.error().str());
        frames += static_cast<size_t>(c->motion.num_frames);
    }

    using clock = std::chrono::steady_clock;
    size_t sink = 0;
    std::vector<double> read_s, parse_s, read_cpu, parse_cpu;
    auto cpu = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
    for (int r = 0; r < repeats; ++r) {
        auto t0 = clock::now();
        double c0 = cpu();
        for (const auto& p : paths) {
            auto c = read_bvh(p);
            if (!c) return fail(c.error().str());
            sink += c->motion.values.size();
        }
        read_s.push_back(std::chrono::duration<double>(clock::now() - t0).count());
        read_cpu.push_back(cpu() - c0);
        t0 = clock::now();
        c0 = cpu();
        for (size_t i = 0; i < texts.size(); ++i) {
            auto c = parse_bvh(texts[i], paths[i]);
            if (!c) return fail(c.error().str());
            sink += c->motion.values.size();
        }
        parse_s.push_back(std::chrono::duration<double>(clock::now() - t0).count());
        parse_cpu.push_back(cpu() - c0);
    }
    if (sink == 0 && frames > 0) return fail("no values read");
    report(json, "bvh_read", read_s, read_cpu, paths.size(), bytes, frames);
    report(json, "bvh_parse", parse_s, parse_cpu, paths.size(), bytes, frames);
    return 0;
}

void declare_bench_bvh(CLI::App& app, Options& o) {
    app.add_option("DIR", o.dir, "folder searched recursively for .bvh files")->required();
    add_json(app, o.json, "one JSON object per line");
    app.add_option("--repeats", o.repeats, "timed passes")->check(integer_in(1, 1000000))->capture_default_str();
}

const Register reg(command<Options>("bench bvh", "BVH reader throughput over every .bvh under DIR: MB/s and files/s, min/median/max", declare_bench_bvh, run_bench_bvh));

}  // namespace
}  // namespace fs::cli
