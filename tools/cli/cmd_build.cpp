// `morphkit build`: neutral + targets -> .glb / .gltf.
#include "cli.hpp"

#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace morphkit::cli {
namespace {

struct BuildArgs {
    std::string neutral;
    std::vector<std::string> targets;  // NAME=PATH or PATH
    std::vector<std::string> targetDirs;
    std::string output;
    std::string normals;
    std::string sparse;
    BuildOptions options;
};

const std::map<std::string, NormalsMode> kNormalsModes{{"auto", NormalsMode::Auto}, {"none", NormalsMode::None}};
const std::map<std::string, SparseMode> kSparseModes{
    {"auto", SparseMode::Auto}, {"always", SparseMode::Always}, {"never", SparseMode::Never}};

template <class E>
std::string nameOf(const std::map<std::string, E>& names, E value) {
    for (const auto& [k, v] : names)
        if (v == value) return k;
    return {};
}

TargetInput parseTargetSpec(const std::string& spec) {
    const size_t eq = spec.find('=');
    // NAME=PATH unless what precedes '=' looks like a path itself.
    if (eq != std::string::npos && eq > 0 && spec.substr(0, eq).find('/') == std::string::npos)
        return {spec.substr(0, eq), spec.substr(eq + 1)};
    return {fs::path(spec).stem().string(), spec};
}

// --target and --targets-dir in the order they were given on the command line.
Result<std::vector<TargetInput>> collectTargets(const CLI::App& cmd, const BuildArgs& args) {
    std::vector<TargetInput> out;
    size_t nextTarget = 0, nextDir = 0;
    for (const CLI::Option* opt : cmd.parse_order()) {
        if (opt->get_name() == "--target" && nextTarget < args.targets.size()) {
            out.push_back(parseTargetSpec(args.targets[nextTarget++]));
        } else if (opt->get_name() == "--targets-dir" && nextDir < args.targetDirs.size()) {
            auto dir = targetsInDir(args.targetDirs[nextDir++], args.neutral);
            if (!dir) return dir.error();
            out.insert(out.end(), dir.value().begin(), dir.value().end());
        }
    }
    return out;
}

Result<Unit> checkOutputPath(const std::string& output) {
    std::string ext = fs::path(output).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb" && ext != ".gltf")
        return Error{ErrorKind::Usage, output, 0, "output must end in .glb or .gltf",
                     "use -o NAME.glb (binary glTF) or -o NAME.gltf (JSON plus .bin)"};
    const fs::path dir = fs::path(output).parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::is_directory(dir, ec))
        return Error{ErrorKind::Output, output, 0, "the output folder does not exist", "create it first"};
    return Unit{};
}

size_t countVertices(const Mesh& mesh) {
    size_t n = 0;
    for (const auto& p : mesh.primitives) n += p.positions.size();
    return n;
}

size_t countTriangles(const Mesh& mesh) {
    size_t n = 0;
    for (const auto& p : mesh.primitives) n += p.indices.size() / 3;
    return n;
}

int runBuild(const CLI::App& cmd, BuildArgs& args) {
    args.options.normals = kNormalsModes.at(args.normals);
    args.options.sparse = kSparseModes.at(args.sparse);
    if (auto ok = checkOutputPath(args.output); !ok) return reportError(ok.error());
    auto targets = collectTargets(cmd, args);
    if (!targets) return reportError(targets.error());
    Diagnostics diag;
    auto asset = importRig(args.neutral, targets.value(), args.options, diag);
    reportWarnings(diag);
    if (!asset) return reportError(asset.error());
    auto files = encodeAsset(asset.value(), args.options, args.output);
    if (!files) return reportError(files.error());
    if (auto ok = writeFilesAtomically(files.value()); !ok) return reportError(ok.error());
    size_t bytes = 0;
    for (const auto& f : files.value()) bytes += f.bytes.size();
    const Asset& a = asset.value();
    std::printf("morphkit: wrote %s: %zu vertices, %zu triangles, %zu primitives, %zu targets, %zu clips, %zu bytes\n",
                args.output.c_str(), countVertices(a.mesh), countTriangles(a.mesh), a.mesh.primitives.size(),
                a.targets.size(), a.clips.size(), bytes);
    return kOk;
}

}  // namespace

void addBuildCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BuildArgs>();
    const BuildOptions defaults;
    args->normals = nameOf(kNormalsModes, defaults.normals);
    args->sparse = nameOf(kSparseModes, defaults.sparse);
    CLI::App* cmd = app.add_subcommand("build", "Build a glTF file with one morph target per expression OBJ");
    cmd->add_option("neutral", args->neutral, "The neutral (rest) OBJ mesh")->required();
    cmd->add_option("--target", args->targets,
                    "A target OBJ, as NAME=PATH or PATH (the name is then the file stem); repeatable, "
                    "order kept")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("--targets-dir", args->targetDirs,
                    "Add every .obj in DIR except the neutral, in name order, named by file stem")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("-o,--output", args->output, "Output file: .glb (binary) or .gltf (JSON + .bin)")->required();
    cmd->add_option("--scale", args->options.scale, "Multiply positions and deltas (0.01: centimetres to metres)")
        ->capture_default_str();
    cmd->add_option("--normals", args->normals,
                    "auto: the neutral's normals, or smooth ones computed for neutral and targets; none: no normals")
        ->check(CLI::IsMember({"auto", "none"}))
        ->capture_default_str();
    cmd->add_option("--sparse", args->sparse, "Sparse target accessors: auto (when smaller), always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    cmd->add_option("--delta-epsilon", args->options.deltaEpsilon,
                    "Delta components with magnitude below this (output units) count as zero")
        ->capture_default_str();
    cmd->callback([cmd, args, &exitCode]() { exitCode = runBuild(*cmd, *args); });
}

}  // namespace morphkit::cli
