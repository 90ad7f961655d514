// The scripted mode's commands (`flowstyle --script FILE`), one per line:
//   load PATH          a clip into the library (a folder: every .bvh under it, as if dropped)
//   style PATH         content PATH
//   map X Y            the style map's cursor, X and Y in 0..1 over the map's extent
//   slider K VALUE     latent slider K (1-based) at VALUE standard deviations
//   strength A         temperature T        start W       seed N        blend PATH W
//                      (start W: TransferOptions::style_start, W in 0..1)
//   adapt N            adaptation steps per style clip (Choices::adapt_steps; 0 = off)
//   analogy 0|1        the Posture analogy checkbox (AppState::posture_analogy)
//   undo               redo
//   wait               until every load, the library and synthesis are done
//   frame N            the playhead to frame N (pauses playback)
//   play N             play the timeline for N drawn frames (what --stats times)
//   rig PATH           the character to export onto (AppState::export_rig_edit; "rig -": C's own)
//   export PATH        screenshot PATH.png        quit
// Blank lines and lines starting with '#' are skipped. A PATH is the rest of the line
// (spaces allowed; blend's weight is the last word). Parsing checks the whole file first:
// an unknown command or a bad argument is an error naming FILE:LINE before anything runs.
// Running them is script_runner.h.
#pragma once

#include "core/common/error.h"

#include <string>
#include <vector>

namespace fs::gui {

struct ScriptCommand {
    enum class Kind { Load, Style, Content, Map, Slider, Strength, Temperature, Start, Adapt, Seed, Analogy, Blend, Undo, Redo, Wait, Frame, Play, Rig, Export, Screenshot, Quit };
    Kind kind = Kind::Quit;
    int line = 0;           // 1-based line in the file
    std::string text;       // the line as written (trimmed), for the printed report
    std::string path;       // load, style, content, blend, rig, export, screenshot
    double a = 0, b = 0;    // map X Y; slider VALUE (a) and K (b); strength; temperature; start; seed; blend W; frame N; play N
};

// `source` names the script in errors.
Result<std::vector<ScriptCommand>> parse_script(const std::string& text, const std::string& source);
Result<std::vector<ScriptCommand>> read_script(const std::string& path);

}  // namespace fs::gui
