// The fuzz targets without libFuzzer: each file named (or each file in a
// directory named) goes through LLVMFuzzerTestOneInput once. make test links
// every target with this main and the ordinary build's objects and replays
// the committed corpus (tests/fuzz/corpus/NAME), so an input that once broke
// a parser stays a test; make fuzz links the same targets with libFuzzer.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <dirent.h>
#include <string>
#include <sys/stat.h>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

bool replay_file(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
        std::fprintf(stderr, "%s: cannot open\n", path.c_str());
        return false;
    }
    std::vector<uint8_t> bytes;
    uint8_t buffer[4096];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.insert(bytes.end(), buffer, buffer + n);
    std::fclose(file);
    (void)LLVMFuzzerTestOneInput(bytes.data(), bytes.size());  // a broken invariant aborts
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    int replayed = 0;
    for (int a = 1; a < argc; ++a) {
        struct stat info {};
        if (stat(argv[a], &info) != 0) {
            std::fprintf(stderr, "%s: no such file or directory\n", argv[a]);
            return 2;
        }
        if (!S_ISDIR(info.st_mode)) {
            if (!replay_file(argv[a])) return 1;
            ++replayed;
            continue;
        }
        DIR* dir = opendir(argv[a]);
        if (dir == nullptr) return 1;
        std::vector<std::string> names;
        while (const dirent* entry = readdir(dir)) {
            if (entry->d_name[0] != '.') names.push_back(entry->d_name);
        }
        closedir(dir);
        for (const std::string& name : names) {
            if (!replay_file(std::string(argv[a]) + "/" + name)) return 1;
            ++replayed;
        }
    }
    std::printf("%s: %d inputs replayed, no invariant broken\n", argc > 0 ? argv[0] : "replay", replayed);
    return replayed > 0 ? 0 : 1;
}
