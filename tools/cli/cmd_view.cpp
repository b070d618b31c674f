// `morphkit view`: serve the browser viewer and a file on 127.0.0.1 (tools/viewer/serve.mjs, run by node).
#include "cli.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#ifndef MORPHKIT_SOURCE_DIR
#define MORPHKIT_SOURCE_DIR "."
#endif

namespace morphkit::cli {
namespace {


// MORPHKIT_VIEWER (serve.mjs itself, or the folder holding it) overrides; then the installed copy
// (BIN/../share/morphkit/tools/viewer, `cmake --install`), then the source tree's.
std::string serverScript() {
    if (const char* env = std::getenv("MORPHKIT_VIEWER"); env && *env) {
        std::string p = env;
        return isDirectory(p) ? p + "/serve.mjs" : p;
    }
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        std::string dir(exe, size_t(n));
        dir = dir.substr(0, dir.rfind('/'));
        const std::string installed = dir + "/../share/morphkit/tools/viewer/serve.mjs";
        if (isFile(installed)) return installed;
    }
    return std::string(MORPHKIT_SOURCE_DIR) + "/tools/viewer/serve.mjs";
}

}  // namespace

void addViewCommand(CLI::App& app, int& exitCode) {
    auto* cmd = app.add_subcommand("view", "Open a glTF file in the browser viewer: serves the viewer page and the file on "
                                           "127.0.0.1, prints the URL and tries xdg-open (needs node)");
    auto file = std::make_shared<std::string>();
    auto port = std::make_shared<int>(-1);
    auto noOpen = std::make_shared<bool>(false);
    cmd->add_option("file", *file, "A .glb or .gltf file (optional: without one the page takes drag and drop)");
    cmd->add_option("--port", *port, "Port on 127.0.0.1 (default 8642, or any free port when that is taken; 0 = any)")
        ->check(CLI::Range(0, 65535));
    cmd->add_flag("--no-open", *noOpen, "Only print the URL; do not run xdg-open");
    cmd->callback([file, port, noOpen, &exitCode] {
        if (!file->empty() && !isFile(*file)) {
            // A FIFO or device would stall the server's reads; a folder is never served whole.
            struct stat st {};
            const bool exists = ::stat(file->c_str(), &st) == 0;
            std::fprintf(stderr, "morphkit: error: %s: %s\nmorphkit: hint: give a .glb or .gltf file\n", file->c_str(),
                         exists ? "not a regular file" : "no such file");
            exitCode = kInput;
            return;
        }
        const std::string script = serverScript();
        if (!isFile(script)) {
            std::fprintf(stderr,
                         "morphkit: error: viewer not found at %s\n"
                         "morphkit: hint: set MORPHKIT_VIEWER to tools/viewer/serve.mjs of a morphkit checkout\n",
                         script.c_str());
            exitCode = kInternal;
            return;
        }
        const char* nodeEnv = std::getenv("MORPHKIT_NODE");
        const std::string node = nodeEnv && *nodeEnv ? nodeEnv : "node";
        std::vector<std::string> args{node, script};
        if (*port >= 0) args.insert(args.end(), {"--port", std::to_string(*port)});
        if (*noOpen) args.push_back("--no-open");
        // The file after "--": a name like "-x.glb" is a file, not an option of the server.
        if (!file->empty()) args.insert(args.end(), {"--", *file});
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        std::fflush(stdout);
        std::fflush(stderr);
        ::execvp(argv[0], argv.data());  // returns only on failure
        std::fprintf(stderr, "morphkit: error: cannot run %s: %s\nmorphkit: hint: install Node.js 20 (tools/setup.sh)\n",
                     node.c_str(), std::strerror(errno));
        exitCode = kInternal;
    });
}

}  // namespace morphkit::cli
