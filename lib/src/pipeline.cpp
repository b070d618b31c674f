// Orchestration of the import stages: neutral -> Mesh, then every target -> Target.
// Targets are parsed on worker threads (parsing dominates at rig scale); results keep input order.
#include "build/build_stages.hpp"
#include "obj/obj_parse.hpp"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <mutex>
#include <filesystem>
#include <fnmatch.h>
#include <set>
#include <thread>
#include "obj/obj.hpp"
#include "mesh/mesh.hpp"
#include "io/input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

struct TargetSlot {
    std::optional<Target> target;
    std::optional<Error> error;
    Diagnostics diag;
};

}  // namespace

Result<Unit> checkBuildOptions(const BuildOptions& options) {
    auto bad = [](const char* option, const char* what, const char* advice) {
        Error e{ErrorKind::Usage, "", 0, what, advice};
        e.option = option;
        return e;
    };
    if (!(options.scale > 0.0f) || !std::isfinite(options.scale))
        return bad("scale", "must be a positive number", "for centimetres to metres use {scale} 0.01");
    if (!(options.deltaEpsilon >= 0.0f) || !std::isfinite(options.deltaEpsilon))
        return bad("deltaEpsilon", "must be zero or positive", "");
    return Unit{};
}

unsigned workerCount(const BuildOptions& options) {
    if (options.threads > 0) return options.threads;
    return std::max(1u, std::thread::hardware_concurrency());
}

Result<Asset> importRig(const std::string& neutralPath, const std::vector<TargetInput>& targets,
                        const BuildOptions& options, Diagnostics& diag, const ImportHooks& hooks) {
    if (auto ok = checkBuildOptions(options); !ok) return ok.error();
    std::set<std::string> names;
    for (const auto& t : targets) {
        bool latin1 = false;
        toUtf8(t.name, latin1);
        if (latin1)
            return Error{ErrorKind::Usage, t.path, 0, "target name '" + t.name + "' is not UTF-8",
                         "name it with {target} NAME=PATH, NAME in UTF-8"};
        if (t.name.empty())
            return Error{ErrorKind::Usage, t.path, 0, "target has an empty name", "use {target} NAME=PATH"};
        if (t.name.find('\0') != std::string::npos)  // a manifest's or rig file's "\u0000"
            return Error{ErrorKind::Usage, t.path, 0, "target name holds a NUL byte", "use {target} NAME=PATH"};
        if (!names.insert(t.name).second)
            return Error{ErrorKind::Usage, t.path, 0, "duplicate target name '" + t.name + "'",
                         "give each target a unique name with {target} NAME=PATH"};
    }
    auto neutral = obj::parseObjFile(neutralPath, diag, ObjRead::WithMaterials, options.limits, !targets.empty());
    if (!neutral) return neutral.error();
    auto mesh = buildMesh(neutral.value(), options, diag);
    if (!mesh) return mesh.error();
    // What the targets no longer need of the neutral once the Mesh is made (its positions and face
    // records stay: deltas and correspondence).
    std::vector<glm::vec2>().swap(neutral.value().texcoords);
    std::vector<glm::vec3>().swap(neutral.value().normals);
    std::vector<int>().swap(neutral.value().faceMaterial);
    // The smooth-normal basis (per-position triangles and the neutral's smooth normals: 11 MB on a
    // 200k-vertex grid) only for targets without normals of their own; made by the first that needs it.
    const MorphBasis none;
    MorphBasis basis;
    std::once_flag basisMade;
    auto basisFor = [&](const TargetView& view) -> const MorphBasis& {
        if (!needsMorphBasis(neutral.value(), view, mesh.value())) return none;
        std::call_once(basisMade, [&] { basis = makeMorphBasis(neutral.value(), mesh.value()); });
        return basis;
    };

    std::vector<TargetSlot> slots(targets.size());
    std::atomic<size_t> next{0};
    std::mutex progressLock;
    ImportProgress progress;
    progress.targetsTotal = targets.size();
    const auto start = std::chrono::steady_clock::now();
    auto work = [&]() {
        ObjScratch scratch;  // this worker's buffers, reused target after target
        for (size_t i = next++; i < targets.size(); i = next++) {
            TargetSlot& slot = slots[i];
            auto read = parseTargetObj(targets[i].path, neutral.value(), slot.diag, options.limits, scratch);
            if (!read) {
                slot.error = read.error();
                continue;
            }
            const TargetView view = scratch.view();
            auto t = computeTarget(targets[i].name, neutral.value(), view, mesh.value(), basisFor(view), options,
                                   slot.diag);
            if (t) slot.target = std::move(t.value());
            else slot.error = t.error();
            if (!hooks.progress) continue;
            std::error_code ec;
            const auto bytes = fs::file_size(targets[i].path, ec);
            std::lock_guard<std::mutex> lock(progressLock);
            ++progress.targetsRead;
            progress.bytesRead += ec ? 0 : uint64_t(bytes);
            progress.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            hooks.progress(progress);
        }
    };
    const size_t workers = std::min<size_t>(workerCount(options), targets.size());
    std::vector<std::thread> pool;
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();

    Asset asset;
    asset.mesh = std::move(mesh.value());
    for (auto& slot : slots) {  // in input order: the first failing target is the one reported
        diag.warnings.insert(diag.warnings.end(), slot.diag.warnings.begin(), slot.diag.warnings.end());
        if (slot.error) return *slot.error;
        asset.targets.push_back(std::move(*slot.target));
    }
    return asset;
}

Result<std::vector<TargetInput>> targetsInDir(const std::string& dir, const std::string& neutralPath,
                                              const std::vector<std::string>& exclude) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return Error{ErrorKind::Input, dir, 0, "{targetsDir} is not a folder", "pass a folder of .obj files"};
    std::vector<fs::path> files;
    size_t excluded = 0;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        std::string ext = entry.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".obj") continue;
        const std::string name = entry.path().filename().string();
        const bool skip = std::any_of(exclude.begin(), exclude.end(), [&](const std::string& glob) {
            return fnmatch(glob.c_str(), name.c_str(), FNM_PERIOD) == 0;
        });
        if (skip) {
            ++excluded;
            continue;
        }
        // A symlink to a file is that file; a link loop, a dangling link, a device, a FIFO or a
        // folder named .obj is an error naming it, never skipped in silence.
        std::error_code st;
        const auto status = entry.status(st);
        if (st || !fs::is_regular_file(status))
            return Error{ErrorKind::Input, entry.path().string(), 0,
                         st ? "cannot be read: " + st.message()
                            : std::string("is ") + (fs::is_directory(status) ? "a folder" : "not a regular file (a device, FIFO or socket)") +
                                  ", not an OBJ file",
                         "remove it from the folder, or leave it out with {exclude}"};
        files.push_back(entry.path());
    }
    if (ec) return Error{ErrorKind::Input, dir, 0, "cannot list folder: " + ec.message(), ""};
    std::sort(files.begin(), files.end());
    const fs::path neutral = fs::weakly_canonical(neutralPath, ec);
    std::vector<TargetInput> out;
    for (const auto& f : files) {
        if (fs::weakly_canonical(f, ec) == neutral) continue;
        out.push_back({f.stem().string(), f.string()});
    }
    if (out.empty() && excluded > 0)
        return Error{ErrorKind::Input, dir, 0,
                     "{exclude} leaves no target: it matches all " + std::to_string(excluded) + " .obj files of the folder",
                     "check the patterns: they match file names such as 'identity*.obj'"};
    return out;
}

}  // namespace morphkit
