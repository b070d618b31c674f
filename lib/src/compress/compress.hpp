// Compact output: quantisation (KHR_mesh_quantization), vertex reordering, meshopt
// (EXT_meshopt_compression) and Draco (KHR_draco_mesh_compression) over morphkit's plain data.
// See docs/compression.md.
// Internal: not installed; the build reaches these through BuildOptions.
#pragma once

#include "morphkit/types.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace morphkit {

// --- quantize.cpp ------------------------------------------------------------------------------
// One grid for the whole mesh (one node): a position p is stored as the non-normalized integer
// q = round((p - offset) / step), and the node transform (translation = offset, uniform scale = step)
// maps it back. Uniform, so the node transform does not bend normals. h = half the largest extent of
// the base (or the largest |delta component| when larger). With B position bits,
// |q| <= L = 2^(B-1) - 1 and step = h / L; with a position error E, step = E (delta rounding), 2E
// (position) or 2E / sqrt(3) (bounded, E a 3D bound); int16 must reach h.
struct PositionGrid {
    glm::vec3 offset{0.0f};  // node.translation: the centre of the base bounds
    float scale = 1.0f;      // node.scale (uniform): one step, output units
    // Bounded rounding only: the largest 3D (Euclidean) error of base and morphed positions, output
    // units (--position-error, or sqrt(3) / 2 steps, the base's own worst case, with --position-bits).
    double bound = 0;
};
PositionGrid positionGrid(const Asset& asset, int positionBits);
// The coarsest step that keeps base and morphed positions within maxError per axis: 2 * maxError
// with position rounding, maxError with delta rounding; an Error (usage) when int16 cannot reach
// the mesh at that step.
Result<PositionGrid> positionGridForError(const Asset& asset, double maxError, MorphRounding rounding);
// The grid `build` uses: options.positionError when set, else options.positionBits.
Result<PositionGrid> positionGrid(const Asset& asset, const BuildOptions& options);
int16_t quantizeSnorm16(float v);  // v in [-1, 1]
int8_t quantizeSnorm8(float v);    // v in [-1, 1]
uint16_t quantizeUnorm16(float v); // v in [0, 1]
// Grid steps, 4 shorts per vertex (the 4th is padding: vertex elements are 4-byte aligned).
std::vector<std::array<int16_t, 4>> quantizePositions(const std::vector<glm::vec3>& p,
                                                                   const PositionGrid& g);
// A delta in whole steps. Delta rounding: round(delta / step), so a morphed position is within one
// step (two roundings); smooth deltas stay smooth, which compresses best. Position rounding: the
// rounded target position minus the rounded base position, so base + delta is the grid point
// nearest the target (within half a step, like the base); costs ~5% more bytes on the ICT rig.
// Bounded: delta rounding, then, for a vertex whose morphed position is more than g.bound (3D) from
// the target, the nonzero components are moved a step at a time (the move that shrinks the error
// most) until it is within; position rounding of the vertex if six moves do not get there (that is
// always within: sqrt(3) / 2 steps <= bound). A zero component stays zero in every mode.
std::vector<std::array<int16_t, 4>> quantizeDeltas(const std::vector<glm::vec3>& base,
                                                                const std::vector<glm::vec3>& d,
                                                                const PositionGrid& g, MorphRounding rounding);
// Every xyz component within [-127, 127]: the deltas can be stored as BYTE.
bool fitsInt8(const std::vector<std::array<int16_t, 4>>& q);
// 4 bytes per vertex, snorm8 (the 4th is padding).
std::vector<std::array<int8_t, 4>> quantizeNormals(const std::vector<glm::vec3>& n);
// The same, as an 8-bit octahedral code decodes (meshopt's OCTAHEDRAL filter, which the meshopt pass
// applies to base normals): the pass then re-encodes the code itself instead of rounding a second
// time (base normal error as gltfpack's: ICT rig mean 0.36 degrees, not 0.40).
std::vector<std::array<int8_t, 4>> quantizeNormalsOct(const std::vector<glm::vec3>& n);
// snorm8 normal deltas (components clamped to [-1, 1]). maxAngle (degrees) <= 0: each component
// rounded. Otherwise each vertex may take, instead of its rounding, any delta within one step of it
// whose morphed normal, normalize(base8 / 127 + delta / 127), stays within max(maxAngle, the
// rounding's own error) degrees of the float one, normalize(base + d); of those, the sequence with
// the fewest zigzag bits between consecutive vertices is kept (a shortest path: the attribute codec
// stores small steps in fewer bits; ICT rig, 1 degree: normal delta streams 87.4 -> 71.2 KB). An
// unmoved vertex stays 0.
std::vector<std::array<int8_t, 4>> quantizeNormalDeltas(const std::vector<std::array<int8_t, 4>>& base8,
                                                        const std::vector<glm::vec3>& base,
                                                        const std::vector<glm::vec3>& d, double maxAngle);

// The largest per-axis error of the quantized file against the float data, in output units:
// base positions, and base + delta of every target at weight 1.
struct QuantizationError {
    double step = 0;         // one quantisation step (node.scale)
    double maxBase = 0;      // <= step / 2
    double maxMorphed = 0;   // <= step (delta rounding), <= step / 2 (position rounding)
};
QuantizationError quantizationError(const Asset& asset, const PositionGrid& grid,
                                                 MorphRounding rounding);

// --- reorder.cpp -------------------------------------------------------------------------------
// Vertex cache then vertex fetch order (meshoptimizer) for each primitive; the base streams and
// every target's deltas are permuted with the same remap, so the targets still line up.
void reorderForCompression(Asset& asset);

// --- meshopt_encode.cpp ------------------------------------------------------------------------
// A GLB (as gltf_write.cpp makes it) -> the same GLB with every vertex, index and animation
// bufferView compressed with EXT_meshopt_compression (vertex codec version 0) or
// KHR_meshopt_compression (vertex codec version 1), required, no fallback data. Views are encoded
// on `threads` workers; the bytes are the same whatever the count.
Result<std::vector<uint8_t>> meshoptCompressGlb(const std::vector<uint8_t>& glb, unsigned threads = 1,
                                                             MeshoptExtension extension = MeshoptExtension::Ext);
// Base normals that already are an 8-bit octahedral decode (quantizeNormalsOct) get that code
// back from the OCTAHEDRAL filter, not a neighbour whose decode differs by a step: where a code from
// meshopt_encodeFilterOct does not decode to the stored snorm8 xyz, the first of its 8 neighbours
// that does replaces it. `code` and `stored`: count x 4 bytes.
void keepOctahedralRoundTrip(uint8_t* code, const uint8_t* stored, size_t count);
// The inverse, for readers without the extension: every compressed view (either extension)
// decoded into buffer 0.
Result<std::vector<uint8_t>> meshoptDecompressGlb(const std::vector<uint8_t>& glb);

// --- draco_encode.cpp -------------------------------------------------------------------------
// KHR_draco_mesh_compression of one primitive's POSITION, NORMAL, TEXCOORD_0 and indices, with the
// vertex order kept (one Draco point per vertex, identity mapping, sequential connectivity), so the
// plain morph target accessors still line up. Each attribute is quantised over its own bounding box:
// a decoded position is within step / 2 per axis, step = the primitive's largest extent / (2^bits - 1).
// The bitstream is decoded again before it is returned; a changed order or count is an Error.
struct DracoSettings {
    int positionBits = 16;
    int normalBits = 10;
    int texcoordBits = 12;
};
struct DracoPrimitive {
    std::vector<uint8_t> bytes;              // the Draco bitstream (one bufferView)
    std::map<std::string, int> attributes;   // glTF attribute name -> Draco attribute unique id
    glm::vec3 positionMin{0.0f};             // bounds of the decoded positions (accessor min/max)
    glm::vec3 positionMax{0.0f};
    double positionStep = 0;                 // one position quantisation step
    double maxPositionError = 0;             // measured on the decode, per axis: <= step / 2
};
Result<DracoPrimitive> dracoEncodePrimitive(const Primitive& primitive,
                                                         const DracoSettings& settings = {});

// --- size report (inspect.cpp) ----------------------------------------------------------------
// Bytes stored in the file's buffers per category (geometry, targets, animation, images, other);
// a meshopt-compressed view counts its compressed bytes.
Result<std::map<std::string, size_t>> bytesByCategoryOfGlb(const std::vector<uint8_t>& glb);

}  // namespace morphkit
