#include "app/gui/options.h"

#include <charconv>
#include <cstdlib>

namespace fs::gui {

namespace {
bool parse_int(const std::string& s, int& out, int lo, int hi) {
    int v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi) return false;
    out = v;
    return true;
}
}  // namespace

const char* usage() {
    return "usage: flowstyle [--style FILE.bvh] [--content FILE.bvh] [--screenshot OUT.png] [--frames N]\n"
           "                 [--size WxH] [--dump-state OUT.json] [--samples N] [--model M.fsm | --no-model]\n"
           "                 [--zero-init] [--export OUT.bvh] [--compare] [--mapping MAP.json]\n"
           "                 [--train-folder DIR --train-out M.fsm [--train-minutes M] [--train-steps N]]\n"
           "                 [--script FILE] [--stats]\n"
           "  --style, --content  clips to open (default: the sample clips in assets/clips)\n"
           "  --screenshot        after loading, run N frames (--frames, default 30), save the window, exit\n"
           "  --size              window size in pixels (default 1600x900)\n"
           "  --dump-state        write the UI state as JSON on exit\n"
           "  --samples           MSAA samples per viewport (default 4, 1 = off)\n"
           "  --model             flow model to load (default: assets/models/flowstyle.fsm or the first *.fsm there)\n"
           "  --no-model          start without a model (the Result viewport stays empty)\n"
           "  --zero-init         start synthesis from the mean pose instead of the content's first frames\n"
           "  --export            write the synthesized result as BVH once it is ready\n"
           "  --mapping           read the content clip with this JSON joint mapping (canonical -> source names)\n"
           "  --compare           start with the content ghosted on the result and foot contacts marked\n"
           "  --train-folder      train a new model on DIR's clips (Model tab) into --train-out,\n"
           "                      for --train-minutes (default 5) or --train-steps; screenshots wait for it\n"
           "  --script            run the commands in FILE (load, style, content, map X Y, slider K V, strength A,\n"
           "                      temperature T, start W, seed N, blend PATH W, undo, redo, wait, frame N, export PATH,\n"
           "                      screenshot PATH.png, quit), one line each; exits 1 on the first failure\n"
           "  --stats             print frame and synthesis timings as one JSON line at exit\n";
}

Result<Options> parse_options(const std::vector<std::string>& args) {
    Options o;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&](const char* what) -> Result<std::string> {
            if (i + 1 >= args.size()) return make_error(a + ": expected " + what);
            return args[++i];
        };
        if (a == "--help" || a == "-h") {
            o.help = true;
        } else if (a == "--no-model") {
            o.no_model = true;
        } else if (a == "--zero-init") {
            o.zero_init = true;
        } else if (a == "--compare") {
            o.compare = true;
        } else if (a == "--mapping") {
            auto v = value("a mapping file");
            if (!v) return v.error();
            o.mapping_path = *v;
        } else if (a == "--train-folder" || a == "--train-out") {
            auto v = value("a path");
            if (!v) return v.error();
            (a == "--train-folder" ? o.train_folder : o.train_out) = *v;
        } else if (a == "--train-minutes") {
            auto v = value("minutes");
            if (!v) return v.error();
            char* end = nullptr;
            o.train_minutes = std::strtod(v->c_str(), &end);
            if (v->empty() || *end != '\0' || !(o.train_minutes > 0) || o.train_minutes > 1e6)
                return make_error("--train-minutes: expected a positive number, found '" + *v + "'");
        } else if (a == "--train-steps") {
            auto v = value("a step count");
            if (!v) return v.error();
            int steps = 0;
            if (!parse_int(*v, steps, 1, 100000000)) return make_error("--train-steps: expected a count >= 1, found '" + *v + "'");
            o.train_steps = steps;
        } else if (a == "--stats") {
            o.stats = true;
        } else if (a == "--style" || a == "--content" || a == "--screenshot" || a == "--dump-state" || a == "--model" ||
                   a == "--export" || a == "--script") {
            auto v = value("a path");
            if (!v) return v.error();
            (a == "--style" ? o.style_path : a == "--content" ? o.content_path
                              : a == "--screenshot"         ? o.screenshot_path
                              : a == "--model"              ? o.model_path
                              : a == "--export"             ? o.export_path
                              : a == "--script"             ? o.script_path
                                                            : o.dump_state_path) = *v;
        } else if (a == "--frames") {
            auto v = value("a frame count");
            if (!v) return v.error();
            if (!parse_int(*v, o.frames, 1, 1000000)) return make_error("--frames: expected a count >= 1, found '" + *v + "'");
        } else if (a == "--samples") {
            auto v = value("a sample count");
            if (!v) return v.error();
            if (!parse_int(*v, o.samples, 1, 16)) return make_error("--samples: expected 1..16, found '" + *v + "'");
        } else if (a == "--size") {
            auto v = value("WxH");
            if (!v) return v.error();
            const size_t x = v->find('x');
            if (x == std::string::npos || !parse_int(v->substr(0, x), o.width, 320, 16384) ||
                !parse_int(v->substr(x + 1), o.height, 240, 16384))
                return make_error("--size: expected WxH with W >= 320 and H >= 240, found '" + *v + "'");
            o.size_given = true;
        } else {
            return make_error("unknown option '" + a + "'");
        }
    }
    if (o.no_model && !o.model_path.empty()) return make_error("--model and --no-model exclude each other");
    if (o.train_folder.empty() != o.train_out.empty()) return make_error("--train-folder and --train-out go together");
    if (!o.script_path.empty() && !o.screenshot_path.empty())
        return make_error("--script and --screenshot exclude each other (the script has its own screenshot command)");
    return o;
}

}  // namespace fs::gui
