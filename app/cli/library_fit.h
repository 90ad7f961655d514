// What `prior` and `metric` share: both fit something over a library's training split and
// write the model file back with it, every other byte of the file unchanged. Owns the
// options they both take (--model, --data, --out, --test-fraction, --exclude-style,
// --threads, --json), the loading of the model file and the library, and the atomic write.
#pragma once

#include "app/cli/default_model.h"

#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace fs::cli {

struct LibraryFitOptions {
    std::string model_path = default_model_path(), out_path;
    std::vector<std::string> data_paths;
    double test_fraction = 0.1;
    std::vector<std::string> exclude_styles;   // labeled clips of these styles are left out (the unseen-style test)
    int threads = 2;
    bool json = false;
};

// Declares the options above; `what` names what OUT gains ("the prior").
void declare_library_fit(CLI::App& app, LibraryFitOptions& o, const std::string& what);

// The model file as read (to write back), the model built from it (its thread pool set to
// o.threads), and the library's dataset (its warnings printed). Errors are ready to print.
struct LibraryFit {
    flow::ModelFileContents contents;
    std::unique_ptr<ThreadPool> pool;
    std::unique_ptr<flow::LoadedModel> model;
    Dataset data;
};
Result<LibraryFit> load_library_fit(const LibraryFitOptions& o);

// contents written to o.out_path atomically.
Status write_library_fit(const LibraryFitOptions& o, const flow::ModelFileContents& contents);

}  // namespace fs::cli
