// Shared by the libFuzzer targets (tests/fuzz, docs/testing.md): a private scratch folder per
// process, so entry points that take a path (inspect, sample, map_Kd lookup) never see real files.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

namespace morphkit_fuzz {

// A folder of our own, removed with its files at a normal exit (a crash leaves it for study).
inline const std::string& scratchDir() {
    static const std::string dir = [] {
        char tmpl[] = "/tmp/morphkit-fuzz-XXXXXX";
        const char* made = ::mkdtemp(tmpl);
        if (!made) { std::perror("mkdtemp"); std::abort(); }
        return std::string(made);
    }();
    static const bool cleanupRegistered = [] {
        std::atexit([] {
            std::remove((dir + "/fuzz.glb").c_str());
            std::remove((dir + "/target.obj").c_str());
            ::rmdir(dir.c_str());
        });
        return true;
    }();
    (void)cleanupRegistered;
    return dir;
}

// Writes `size` bytes to `name` inside the scratch folder and returns its path.
inline std::string writeScratch(const std::string& name, const uint8_t* data, size_t size) {
    const std::string path = scratchDir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out) { std::perror(path.c_str()); std::abort(); }
    return path;
}

}  // namespace morphkit_fuzz
