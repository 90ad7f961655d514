#include "core/common/npy.h"

#include "core/common/atomic_file.h"

#include <cstring>

namespace fs {

namespace {

size_t item_size(NpyType t) {
    switch (t) {
        case NpyType::F32: return 4;
        case NpyType::F64: return 8;
        case NpyType::I64: return 8;
        case NpyType::I32: return 4;
        case NpyType::U8: return 1;
    }
    return 0;
}

const char* descr(NpyType t) {
    switch (t) {
        case NpyType::F32: return "<f4";
        case NpyType::F64: return "<f8";
        case NpyType::I64: return "<i8";
        case NpyType::I32: return "<i4";
        case NpyType::U8: return "|u1";
    }
    return "";
}

template <class T>
std::vector<T> convert(const NpyArray& a) {
    std::vector<T> out(static_cast<size_t>(a.size()));
    const uint8_t* p = a.bytes.data();
    for (size_t i = 0; i < out.size(); ++i) {
        switch (a.type) {
            case NpyType::F32: { float v; std::memcpy(&v, p + 4 * i, 4); out[i] = static_cast<T>(v); break; }
            case NpyType::F64: { double v; std::memcpy(&v, p + 8 * i, 8); out[i] = static_cast<T>(v); break; }
            case NpyType::I64: { int64_t v; std::memcpy(&v, p + 8 * i, 8); out[i] = static_cast<T>(v); break; }
            case NpyType::I32: { int32_t v; std::memcpy(&v, p + 4 * i, 4); out[i] = static_cast<T>(v); break; }
            case NpyType::U8: out[i] = static_cast<T>(p[i]); break;
        }
    }
    return out;
}

Status write_raw(const std::string& path, const std::vector<int64_t>& shape, NpyType t, const void* data) {
    int64_t n = 1;
    for (int64_t d : shape) {
        if (d < 0) return file_error(path, "negative dimension in npy shape");
        n *= d;
    }
    std::string shp = "(";
    for (size_t i = 0; i < shape.size(); ++i) {
        shp += std::to_string(shape[i]);
        if (shape.size() == 1 || i + 1 < shape.size()) shp += ",";
        if (i + 1 < shape.size()) shp += " ";
    }
    shp += ")";
    std::string header = std::string("{'descr': '") + descr(t) + "', 'fortran_order': False, 'shape': " + shp + ", }";
    size_t total = 10 + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    uint16_t hl = static_cast<uint16_t>(header.size());
    out += static_cast<char>(hl & 0xff);
    out += static_cast<char>(hl >> 8);
    out += header;
    out.append(static_cast<const char*>(data), static_cast<size_t>(n) * item_size(t));
    return write_file_atomic(path, out);
}

}  // namespace

int64_t NpyArray::size() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return n;
}
std::vector<float> NpyArray::to_f32() const { return convert<float>(*this); }
std::vector<double> NpyArray::to_f64() const { return convert<double>(*this); }
std::vector<int64_t> NpyArray::to_i64() const { return convert<int64_t>(*this); }

Result<NpyArray> read_npy(const std::string& path) {
    auto file = read_file(path);
    if (!file) return file.error();
    const std::string& s = *file;
    if (s.size() < 10 || s.compare(0, 6, "\x93NUMPY") != 0) return file_error(path, "not a .npy file (bad magic)");
    int major = static_cast<uint8_t>(s[6]);
    size_t hl, off;
    if (major == 1) {
        hl = static_cast<uint8_t>(s[8]) | (static_cast<size_t>(static_cast<uint8_t>(s[9])) << 8);
        off = 10;
    } else if (major == 2 || major == 3) {
        if (s.size() < 12) return file_error(path, "truncated .npy header");
        hl = 0;
        for (int i = 0; i < 4; ++i) hl |= static_cast<size_t>(static_cast<uint8_t>(s[8 + i])) << (8 * i);
        off = 12;
    } else {
        return file_error(path, "unsupported .npy version " + std::to_string(major));
    }
    if (off + hl > s.size()) return file_error(path, "truncated .npy header");
    std::string h = s.substr(off, hl);
    NpyArray a;
    auto field = [&](const std::string& key) -> std::string {
        size_t k = h.find("'" + key + "'");
        if (k == std::string::npos) return {};
        size_t c = h.find(':', k);
        return c == std::string::npos ? std::string() : h.substr(c + 1);
    };
    std::string d = field("descr");
    if (d.find("<f4") != std::string::npos) a.type = NpyType::F32;
    else if (d.find("<f8") != std::string::npos) a.type = NpyType::F64;
    else if (d.find("<i8") != std::string::npos) a.type = NpyType::I64;
    else if (d.find("<i4") != std::string::npos) a.type = NpyType::I32;
    else if (d.find("|u1") != std::string::npos || d.find("|b1") != std::string::npos) a.type = NpyType::U8;
    else return file_error(path, "unsupported .npy dtype in header: " + h);
    std::string fo = field("fortran_order");
    if (fo.substr(0, fo.find(',')).find("True") != std::string::npos)
        return file_error(path, "Fortran-order .npy arrays are not supported");
    std::string sh = field("shape");
    size_t lp = sh.find('('), rp = sh.find(')');
    if (lp == std::string::npos || rp == std::string::npos) return file_error(path, "bad shape in .npy header");
    std::string dims = sh.substr(lp + 1, rp - lp - 1);
    size_t i = 0;
    while (i < dims.size()) {
        while (i < dims.size() && (dims[i] == ' ' || dims[i] == ',')) ++i;
        if (i >= dims.size()) break;
        size_t j = i;
        while (j < dims.size() && dims[j] >= '0' && dims[j] <= '9') ++j;
        if (j == i) return file_error(path, "bad shape in .npy header");
        a.shape.push_back(std::stoll(dims.substr(i, j - i)));
        i = j;
    }
    size_t data_off = off + hl;
    // Overflow-safe: stop multiplying once past what the file can hold.
    const size_t have = s.size() - data_off;
    size_t need = item_size(a.type);
    for (int64_t dd : a.shape) {
        if (dd != 0 && need > have / static_cast<size_t>(dd))
            return file_error(path, "truncated .npy data: the header's shape needs more bytes than the file's " + std::to_string(have));
        need *= static_cast<size_t>(dd);
    }
    if (need > have)
        return file_error(path, "truncated .npy data: header promises " + std::to_string(need) +
                                    " bytes, file has " + std::to_string(have));
    a.bytes.assign(s.begin() + static_cast<long>(data_off), s.begin() + static_cast<long>(data_off + need));
    return a;
}

Status write_npy(const std::string& p, const std::vector<int64_t>& s, const float* d) { return write_raw(p, s, NpyType::F32, d); }
Status write_npy(const std::string& p, const std::vector<int64_t>& s, const double* d) { return write_raw(p, s, NpyType::F64, d); }
Status write_npy(const std::string& p, const std::vector<int64_t>& s, const int64_t* d) { return write_raw(p, s, NpyType::I64, d); }
Status write_npy(const std::string& p, const std::vector<int64_t>& s, const uint8_t* d) { return write_raw(p, s, NpyType::U8, d); }

}  // namespace fs
