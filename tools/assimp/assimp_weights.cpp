// What assimp (Debian 12's libassimp 5.2) makes of a glTF file's morph targets and weight
// animations, as JSON on stdout, for tests/e2e/engines.test.mjs: per mesh its anim-mesh (target)
// names, whether a target's positions are finite, the largest base |coordinate|; per animation its
// morph-mesh channels with their keys (time in seconds, then the weight of each target index).
//   morphkit_assimp_weights FILE
// Exit status: 0 imported, 1 assimp refused the file (its message on stdout as "error"), 2 usage.
#include <assimp/Importer.hpp>
#include <assimp/anim.h>
#include <assimp/scene.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;  // never in the names the tests use
        out += c;
    }
    return out + "\"";
}

void printMeshes(const aiScene* scene) {
    std::printf("\"meshes\":[");
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        double extent = 0;
        for (unsigned v = 0; v < mesh->mNumVertices; ++v)
            for (int c = 0; c < 3; ++c) extent = std::fmax(extent, std::fabs(double(mesh->mVertices[v][c])));
        std::printf("%s{\"name\":%s,\"vertices\":%u,\"maxAbsCoordinate\":%.9g,\"targets\":[", m ? "," : "",
                    quoted(mesh->mName.C_Str()).c_str(), mesh->mNumVertices, extent);
        for (unsigned t = 0; t < mesh->mNumAnimMeshes; ++t) {
            const aiAnimMesh* am = mesh->mAnimMeshes[t];
            // The largest displacement of the target from the base, in the file's units.
            double moved = 0;
            for (unsigned v = 0; am->mVertices && v < am->mNumVertices && v < mesh->mNumVertices; ++v)
                moved = std::fmax(moved, double((am->mVertices[v] - mesh->mVertices[v]).Length()));
            std::printf("%s{\"name\":%s,\"maxDisplacement\":%.9g}", t ? "," : "", quoted(am->mName.C_Str()).c_str(),
                        std::isfinite(moved) ? moved : -1.0);
        }
        std::printf("]}");
    }
    std::printf("]");
}

void printAnimations(const aiScene* scene) {
    std::printf(",\"animations\":[");
    for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
        const aiAnimation* anim = scene->mAnimations[a];
        const double tps = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1.0;
        std::printf("%s{\"name\":%s,\"ticksPerSecond\":%.9g,\"channels\":[", a ? "," : "",
                    quoted(anim->mName.C_Str()).c_str(), anim->mTicksPerSecond);
        for (unsigned c = 0; c < anim->mNumMorphMeshChannels; ++c) {
            const aiMeshMorphAnim* ch = anim->mMorphMeshChannels[c];
            std::printf("%s{\"name\":%s,\"keys\":[", c ? "," : "", quoted(ch->mName.C_Str()).c_str());
            for (unsigned k = 0; k < ch->mNumKeys; ++k) {
                const aiMeshMorphKey& key = ch->mKeys[k];
                std::printf("%s{\"time\":%.9g,\"values\":[", k ? "," : "", key.mTime / tps);
                for (unsigned i = 0; i < key.mNumValuesAndWeights; ++i) std::printf("%s%u", i ? "," : "", key.mValues[i]);
                std::printf("],\"weights\":[");
                for (unsigned i = 0; i < key.mNumValuesAndWeights; ++i)
                    std::printf("%s%.9g", i ? "," : "", key.mWeights[i]);
                std::printf("]}");
            }
            std::printf("]}");
        }
        std::printf("]}");
    }
    std::printf("]");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: morphkit_assimp_weights FILE\n");
        return 2;
    }
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(argv[1], 0);  // no post-processing: the importer's own reading
    if (!scene) {
        std::printf("{\"status\":\"error\",\"error\":%s}\n", quoted(importer.GetErrorString()).c_str());
        return 1;
    }
    std::printf("{\"status\":\"loaded\",");
    printMeshes(scene);
    printAnimations(scene);
    std::printf("}\n");
    return 0;
}
