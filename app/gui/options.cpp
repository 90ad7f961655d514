#include "app/gui/options.h"

#include "app/common/validators.h"

#include <CLI/CLI.hpp>

#include <cstdint>

namespace fs::gui {

namespace {

// WxH, W >= 320 and H >= 240 (what the editor's layout needs).
CLI::Validator window_size(Options& o) {
    return CLI::Validator(
        [&o](std::string& s) -> std::string {
            const size_t x = s.find('x');
            int64_t w = 0, h = 0;
            if (x == std::string::npos || !cli::parse_integer_in(s.substr(0, x), 320, 16384, w) ||
                !cli::parse_integer_in(s.substr(x + 1), 240, 16384, h))
                return "expected WxH with W >= 320 and H >= 240, got '" + s + "'";
            o.width = static_cast<int>(w);
            o.height = static_cast<int>(h);
            o.size_given = true;
            return {};
        },
        "");
}

// The editor's options, declared once: parsing, --help and every usage error come from here.
void declare(CLI::App& app, Options& o) {
    app.add_option("--style", o.style_path, "style clip to open (with neither --style nor --content: an elderly walk of assets/clips)")->type_name("FILE.bvh");
    app.add_option("--content", o.content_path, "content clip to open (with neither: a normal walk of assets/clips)")->type_name("FILE.bvh");
    auto* shot = app.add_option("--screenshot", o.screenshot_path,
                                "after loading, run --frames frames, save the window as this PNG and exit")->type_name("OUT.png");
    app.add_option("--frames", o.frames, "frames a screenshot run draws first")->type_name("N")->check(cli::integer_in(1, 1000000))->capture_default_str();
    app.add_option("--size", "window size in pixels (default 1600x900, else the saved size)")->type_name("WxH")->check(window_size(o));
    app.add_option("--dump-state", o.dump_state_path, "write the UI state as JSON on exit")->type_name("OUT.json");
    app.add_option("--samples", o.samples,
                   "MSAA samples per viewport (1 = off; 0 = 4 on a GPU, 1 on a software renderer, where the "
                   "viewports are drawn straight into the window)")
        ->type_name("N")->check(cli::integer_in(0, 16))->capture_default_str();
    auto* model = app.add_option("--model", o.model_path,
                                 "flow model to load (default: assets/models/flowstyle.fsm or the first *.fsm there)")->type_name("M.fsm");
    app.add_flag("--no-model", o.no_model, "start without a model (the Result viewport stays empty)")->excludes(model);
    app.add_option("--adapt-steps", o.adapt_steps, "fine-tune the model on each style clip for N Adam steps (0: off)")
        ->type_name("N")->check(cli::integer_in(0, style::kMaxAdaptSteps))->capture_default_str();
    app.add_flag("--zero-init", o.zero_init, "start synthesis from the mean pose instead of the content's first frames");
    app.add_option("--export", o.export_path, "write the synthesized result as BVH once it is ready")->type_name("OUT.bvh");
    app.add_option("--mapping", o.mapping_path, "read the content clip with this JSON joint mapping (canonical -> source names)")->type_name("MAP.json");
    app.add_flag("--compare", o.compare, "start with the content ghosted on the result and foot contacts marked");
    auto* folder = app.add_option("--train-folder", o.train_folder,
                                  "train a new model on this folder's clips (Model tab); screenshots wait for it")->type_name("DIR");
    auto* out = app.add_option("--train-out", o.train_out, "where that training writes the model")->type_name("M.fsm");
    folder->needs(out);
    out->needs(folder);
    app.add_option("--train-minutes", o.train_minutes, "training budget in minutes")->type_name("M")
        ->check(cli::number_in(0, 1e6, true))
        ->capture_default_str();
    app.add_option("--train-steps", o.train_steps, "training budget in steps (0: the minutes alone)")->type_name("N")
        ->check(cli::integer_in(1, 100000000));
    app.add_option("--script", o.script_path,
                   "run the commands in FILE (load, style, content, map X Y, slider K V, strength A, temperature T, "
                   "start W, seed N, blend PATH W, undo, redo, wait, frame N, play N, rig PATH, export PATH, screenshot PATH.png, quit), "
                   "one line each; exits 1 on the first failure")->type_name("FILE")
        ->excludes(shot);
    app.add_flag("--stats", o.stats, "print frame and synthesis timings as one JSON line at exit");
    app.add_flag("--check-panel-cache", o.check_panel_cache,
                 "compare each frame's window with a full redraw (tests; the counts go to --stats)");
}

}  // namespace

Result<Options> parse_options(const std::vector<std::string>& args) {
    Options o;
    CLI::App app{"flowstyle: the motion style editor", "flowstyle"};
    app.get_formatter()->column_width(34);
    declare(app, o);
    std::vector<std::string> reversed(args.rbegin(), args.rend());   // CLI11 takes a vector last-first
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        o.help = app.help();
    } catch (const CLI::ParseError& e) {
        return make_error(e.what());
    }
    return o;
}

}  // namespace fs::gui
