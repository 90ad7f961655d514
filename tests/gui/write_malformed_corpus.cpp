// write_malformed_corpus DIR: writes every case of the malformed BVH corpus
// (tests/motion/bvh_malformed_cases.h) to DIR/NAME, byte for byte, and prints the paths.
#include "motion/bvh_malformed_cases.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: write_malformed_corpus DIR\n");
        return 2;
    }
    std::filesystem::create_directories(argv[1]);
    for (const malformed::Case& c : malformed::kCases) {
        const std::filesystem::path p = std::filesystem::path(argv[1]) / c.name;
        std::ofstream f(p, std::ios::binary);
        f.write(c.text.data(), static_cast<std::streamsize>(c.text.size()));
        if (!f) {
            std::fprintf(stderr, "write_malformed_corpus: could not write %s\n", p.c_str());
            return 1;
        }
        std::printf("%s\n", p.c_str());
    }
    return 0;
}
