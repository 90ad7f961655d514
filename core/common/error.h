// Error values: what went wrong, where (file, line, column) and why.
//
// Every fallible core call returns Result<T>. Front ends print Error::str() (the CLI on
// stderr, the GUI in a panel); nothing in core throws across its public API.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace fs {

// What a caller may want to tell apart without reading the message.
enum class ErrorKind {
    failed,      // bad input or a failed operation: show the message
    cancelled,   // the caller asked the job to stop (not a failure to report)
};

struct Error {
    std::string file;     // path as given by the caller; empty when not about a file
    int line = 0;         // 1-based; 0 when not known
    int column = 0;       // 1-based; 0 when not known
    std::string message;  // what was expected and what was found
    ErrorKind kind = ErrorKind::failed;

    bool cancelled() const { return kind == ErrorKind::cancelled; }

    // "walk.bvh:57:12: expected a number after OFFSET, found 'abc'"
    std::string str() const {
        std::string s;
        if (!file.empty()) s += file + ":";
        if (line > 0) s += std::to_string(line) + ":";
        if (line > 0 && column > 0) s += std::to_string(column) + ":";
        if (!s.empty()) s += " ";
        return s + message;
    }
};

inline Error make_error(std::string message) { return Error{{}, 0, 0, std::move(message)}; }
inline Error file_error(std::string file, std::string message) {
    return Error{std::move(file), 0, 0, std::move(message)};
}
// `e`, naming `file` where it names none yet (raised below the layer that knew the path).
inline Error in_file(Error e, const std::string& file) {
    if (e.file.empty()) e.file = file;
    return e;
}
// A job stopped at the caller's request.
inline Error cancelled_error() { return Error{{}, 0, 0, "cancelled", ErrorKind::cancelled}; }

// A value or an Error. Deliberately small: ok(), value(), error(), operator bool.
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { assert(ok()); return std::get<0>(v_); }
    const T& value() const& { assert(ok()); return std::get<0>(v_); }
    T&& value() && { assert(ok()); return std::get<0>(std::move(v_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { assert(!ok()); return std::get<1>(v_); }

private:
    std::variant<T, Error> v_;
};

// Result<void>: success or an Error.
struct Ok {};
using Status = Result<Ok>;
inline Status ok_status() { return Status(Ok{}); }

}  // namespace fs
