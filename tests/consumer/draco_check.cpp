// The tinygltf/Draco clash stays solved in an installed libmorphkit (docs/design.md): Debian's
// libdraco.so exports its own older tinygltf, and this program links both. It writes a Draco-compressed
// file (Draco's encoder) and reads it back with inspectFile and sampleFile (our hidden tinygltf,
// decoding KHR_draco_mesh_compression through Draco's decoder) in the same process.
#include <morphkit/build.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    morphkit::BuildArraysOptions options;
    options.neutral.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0};
    options.neutral.faceSizes = {4, 4};
    options.neutral.indices = {0, 1, 2, 3, 1, 4, 5, 2};
    morphkit::TargetArrays fold;
    fold.name = "fold";
    fold.indices = {4, 5};
    fold.deltas = {0, 0, 1, 0, 0, 1};
    options.targets.push_back(fold);
    options.clips.animation.frames = 10;
    options.build.compress = morphkit::Compression::Draco;
    options.output = argv[1];
    auto built = morphkit::buildFromArrays(options);
    if (!built) return std::fprintf(stderr, "build: %s\n", built.error().message.c_str()), 1;
    morphkit::Diagnostics diag;
    auto inspected = morphkit::inspectFile(argv[1], diag);
    if (!inspected) return std::fprintf(stderr, "inspect: %s\n", inspected.error().message.c_str()), 1;
    const auto& prim = inspected.value().meshes.at(0).primitives.at(0);
    if (prim.compression.empty() || prim.vertices != 6)
        return std::fprintf(stderr, "inspect: expected a Draco primitive of 6 vertices\n"), 1;
    auto sampled = morphkit::sampleFile(argv[1], {}, diag);
    if (!sampled || sampled.value().clips.at(0).rows.back().at(0) != 1.0)
        return std::fprintf(stderr, "sample: the clip does not end at weight 1\n"), 1;
    std::printf("draco: wrote and read back %s (%s, %zu vertices)\n", argv[1], prim.compression[0].c_str(), prim.vertices);
    return 0;
}
