#include "app/gui/file_browser.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace fs::gui {

namespace stdfs = std::filesystem;

namespace {
bool listed(const stdfs::path& p, const std::vector<std::string>& extensions) {
    if (extensions.empty()) return true;
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}
}  // namespace

void FileBrowser::open(const std::string& path) {
    std::error_code ec;
    stdfs::path p = path.empty() ? stdfs::current_path(ec) : stdfs::path(path);
    stdfs::path abs = stdfs::weakly_canonical(p, ec);
    if (ec) abs = p;
    std::vector<Entry> list;
    stdfs::directory_iterator it(abs, stdfs::directory_options::skip_permission_denied, ec);
    if (ec) {
        error = abs.string() + ": " + ec.message();
        folder = abs.string();
        entries.clear();
        selected = -1;
        return;
    }
    for (const stdfs::directory_iterator end; it != end; it.increment(ec)) {
        if (ec) break;
        const stdfs::directory_entry& de = *it;
        std::error_code e2;
        const bool dir = de.is_directory(e2);
        const std::string name = de.path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        if (dir) {
            list.push_back({name, true, 0});
        } else if (listed(de.path(), extensions)) {
            const std::uintmax_t size = de.file_size(e2);
            list.push_back({name, false, e2 ? 0 : size});
        }
    }
    std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) {
        if (a.is_dir != b.is_dir) return a.is_dir;
        return a.name < b.name;
    });
    folder = abs.string();
    entries = std::move(list);
    error = ec ? folder + ": " + ec.message() : std::string();
    selected = -1;
}

void FileBrowser::up() {
    const stdfs::path p(folder);
    if (p.has_parent_path() && p.parent_path() != p) open(p.parent_path().string());
}

std::string FileBrowser::path_of(const Entry& e) const { return (stdfs::path(folder) / e.name).string(); }

}  // namespace fs::gui
