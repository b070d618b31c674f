// Vertex order for compression: meshoptimizer's vertex cache order for the triangles, then vertex
// fetch order for the vertices. One remap per primitive is applied to the base streams and to every
// target's deltas alike, so nothing downstream needs to know the order changed.
#include "compress/compress.hpp"

#include <meshoptimizer.h>

#include <algorithm>

namespace morphkit {
namespace {

// out[remap[i]] = in[i]; an empty stream (no normals, no texcoords) stays empty.
template <class T>
void permute(std::vector<T>& v, const std::vector<unsigned int>& remap) {
    if (v.empty()) return;
    std::vector<T> out(v.size());
    for (size_t i = 0; i < v.size(); ++i) out[remap[i]] = v[i];
    v.swap(out);
}

// The same for compact deltas: dense ones permuted, sparse ones renumbered and put back in
// increasing vertex order.
void permute(DeltaArray& d, const std::vector<unsigned int>& remap) {
    if (d.dense) {
        permute(d.values, remap);
        return;
    }
    std::vector<std::pair<uint32_t, glm::vec3>> moved(d.indices.size());
    for (size_t j = 0; j < d.indices.size(); ++j) moved[j] = {remap[d.indices[j]], d.values[j]};
    std::sort(moved.begin(), moved.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (size_t j = 0; j < moved.size(); ++j) {
        d.indices[j] = moved[j].first;
        d.values[j] = moved[j].second;
    }
}

}  // namespace

void reorderForCompression(Asset& asset) {
    for (size_t p = 0; p < asset.mesh.primitives.size(); ++p) {
        Primitive& prim = asset.mesh.primitives[p];
        const size_t vertices = prim.positions.size();
        if (vertices == 0 || prim.indices.empty()) continue;
        std::vector<unsigned int> cached(prim.indices.size());
        meshopt_optimizeVertexCacheStrip(cached.data(), prim.indices.data(), prim.indices.size(), vertices);
        std::vector<unsigned int> remap(vertices);
        size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), cached.data(), cached.size(), vertices);
        // Vertices no triangle uses are kept, after the used ones, in their old order: the vertex
        // count (and so every target's count) must not change.
        for (auto& r : remap)
            if (r == ~0u) r = unsigned(used++);
        meshopt_remapIndexBuffer(prim.indices.data(), cached.data(), cached.size(), remap.data());
        permute(prim.objPosition, remap);
        permute(prim.objCorner, remap);
        permute(prim.positions, remap);
        permute(prim.normals, remap);
        permute(prim.texcoords, remap);
        for (Target& t : asset.targets) {
            if (p < t.positionDeltas.size()) permute(t.positionDeltas[p], remap);
            if (p < t.normalDeltas.size()) permute(t.normalDeltas[p], remap);
        }
    }
}

}  // namespace morphkit
