#include "core/common/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace fs {

static std::string os_reason() { return std::strerror(errno); }

Status write_file_atomic(const std::string& path, std::string_view bytes) {
    static std::atomic<unsigned> counter{0};
    std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return file_error(path, "cannot create temporary file '" + tmp + "': " + os_reason());
    const char* p = bytes.data();
    size_t left = bytes.size();
    while (left > 0) {
        ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            std::string why = os_reason();
            ::close(fd);
            ::unlink(tmp.c_str());
            return file_error(path, "write failed: " + why);
        }
        p += n;
        left -= static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        std::string why = os_reason();
        ::unlink(tmp.c_str());
        return file_error(path, "flush failed: " + why);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::string why = os_reason();
        ::unlink(tmp.c_str());
        return file_error(path, "rename from temporary file failed: " + why);
    }
    return ok_status();
}

Result<std::string> read_file(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return file_error(path, "cannot open: " + os_reason());
    std::string data;
    char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
    bool failed = std::ferror(f);
    std::fclose(f);
    if (failed) return file_error(path, "read failed");
    return data;
}

}  // namespace fs
