// FileBrowser: the listing behind the Clips panel's browser and the file dialogs: one
// folder's sub-folders and the files with one of `extensions` (.bvh by default; case
// does not matter; empty = every file), sorted by name, folders first. Listing errors
// (missing folder, no permission) become a message, never an exception.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fs::gui {

struct FileBrowser {
    struct Entry {
        std::string name;
        bool is_dir = false;
        std::uintmax_t size = 0;   // bytes, files only
    };

    std::vector<std::string> extensions{".bvh"};   // lower case, with the dot
    std::string folder;            // absolute, as listed
    std::vector<Entry> entries;
    std::string error;             // why the last open() listed nothing
    int selected = -1;             // index into entries

    void open(const std::string& path);
    void up();                     // to the parent folder
    std::string path_of(const Entry& e) const;
};

}  // namespace fs::gui
