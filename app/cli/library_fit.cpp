#include "app/cli/library_fit.h"

#include "app/cli/command.h"
#include "app/cli/inputs.h"

#include "core/common/atomic_file.h"

namespace fs::cli {

void declare_library_fit(CLI::App& app, LibraryFitOptions& o, const std::string& what) {
    app.add_option("--model", o.model_path, "M.fsm")->capture_default_str();
    app.add_option("--data", o.data_paths, "BVH files or folders: the library")->required();
    add_out(app, o.out_path, "OUT.fsm: the model with " + what + " (atomic; may be M)");
    app.add_option("--test-fraction", o.test_fraction, "held-out fraction left out of the fit (by a hash of the name)")
        ->check(number_in(0, 1, false, true))
        ->capture_default_str();
    app.add_option("--exclude-style", o.exclude_styles, "leave out every clip of this style (the unseen-style test); repeatable");
    add_threads(app, o.threads, 64);
    add_json(app, o.json);
}

Result<LibraryFit> load_library_fit(const LibraryFitOptions& o) {
    auto contents = flow::read_model_file(o.model_path);
    if (!contents) return contents.error();
    auto loaded = flow::model_from_contents(*contents, o.model_path);
    if (!loaded) return loaded.error();
    LibraryFit f;
    f.contents = std::move(contents).value();
    f.pool = std::make_unique<ThreadPool>(o.threads);
    f.model = std::make_unique<flow::LoadedModel>(std::move(loaded).value());
    f.model->model.set_thread_pool(f.pool.get());
    DatasetOptions dopt;
    dopt.test_fraction = o.test_fraction;
    dopt.threads = o.threads;
    dopt.exclude_styles = o.exclude_styles;
    auto data = build_dataset(o.data_paths, dopt);
    if (!data) return data.error();
    print_warnings(data->warnings);
    f.data = std::move(data).value();
    return f;
}

Status write_library_fit(const LibraryFitOptions& o, const flow::ModelFileContents& contents) {
    return write_file_atomic(o.out_path, flow::encode_model_file(contents));
}

}  // namespace fs::cli
