// KHR_meshopt_compression's vertex codec version 1 (meshopt_v1_encode.cpp, meshopt_v1_decode.cpp):
// round trips over every kind of stream morphkit writes, version 0 streams from meshoptimizer 0.18,
// the COLOR filter, and corrupt streams (each an error, never a crash or a read past the stream:
// the streams are copied into buffers of exactly their size, so ASan builds catch any overread).
// The bit-exact check against npm meshoptimizer 1.3.0's decoders is tests/e2e/meshopt_v1.test.mjs.
#include "fixtures.hpp"
#include "compress/meshopt_v1.hpp"
#include "gltf/gltf_model.hpp"
#include "compress/compress.hpp"

#include <catch2/catch.hpp>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

using namespace morphkit;
using json = nlohmann::json;

namespace {

// Streams shaped like morphkit's: quantised positions (uint16 x3 + pad), snorm8 normals, small
// int16 morph deltas, mostly-zero deltas, float animation keys, random bytes, constants.
std::vector<uint8_t> makeStream(const std::string& kind, size_t count, size_t stride, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint8_t> b(count * stride, 0);
    for (size_t i = 0; i < count; ++i) {
        uint8_t* e = b.data() + i * stride;
        for (size_t k = 0; k + 1 < stride; k += 2) {
            uint16_t v = 0;
            if (kind == "positions") v = uint16_t(8000 + 3000 * std::sin(0.01 * double(i) + double(k)) + rng() % 7);
            else if (kind == "deltas") v = uint16_t(int16_t(int(rng() % 41) - 20));
            else if (kind == "sparse") v = uint16_t(rng() % 13 == 0 ? int16_t(int(rng() % 200) - 100) : 0);
            else if (kind == "random") v = uint16_t(rng());
            else if (kind == "constant") v = uint16_t(0x1234 + k);
            // Two signed bytes; the high one shifted as unsigned (a negative value shifted is UB).
            else if (kind == "normals") v = uint16_t(uint8_t(int8_t(rng() % 255 - 127)) | (uint8_t(int8_t(rng() % 255 - 127)) << 8));
            std::memcpy(e + k, &v, 2);
        }
        if (kind == "floats")
            for (size_t k = 0; k < stride; k += 4) {
                const float f = float(i) / 30.0f + float(k) * 0.25f + float(rng() % 3) * 1e-4f;
                std::memcpy(e + k, &f, 4);
            }
    }
    return b;
}

// The encoded stream in a heap block of exactly its size, decoded.
Result<Unit> decodeExact(std::vector<uint8_t>& out, size_t count, size_t stride, const std::vector<uint8_t>& enc,
                         size_t bytes) {
    std::unique_ptr<uint8_t[]> exact(new uint8_t[bytes ? bytes : 1]);
    if (bytes) std::memcpy(exact.get(), enc.data(), bytes);
    out.assign(count * stride, 0xcd);
    return decodeVertexStream(out.data(), count, stride, exact.get(), bytes);
}

}  // namespace

TEST_CASE("v1 round trip: every stream kind, strides 4..64, counts 0, 1, odd and block edges", "[meshopt_v1]") {
    const std::vector<std::string> kinds = {"positions", "normals", "deltas", "sparse", "floats", "random", "constant"};
    const std::vector<size_t> counts = {0, 1, 2, 3, 15, 16, 17, 31, 33, 127, 128, 129, 255, 256, 257, 1000, 4099};
    uint32_t seed = 1;
    for (size_t stride = 4; stride <= 64; stride += 4)
        for (const auto& kind : kinds)
            for (size_t count : counts) {
                const auto data = makeStream(kind, count, stride, seed++);
                const auto enc = encodeVertexStreamV1(data.data(), count, stride);
                INFO(kind << " count " << count << " stride " << stride);
                REQUIRE(enc.size() >= 1 + 24);
                CHECK(enc[0] == 0xa1);
                std::vector<uint8_t> out;
                auto rc = decodeExact(out, count, stride, enc, enc.size());
                INFO((rc ? std::string() : rc.error().message));
                REQUIRE(rc);
                CHECK(out == data);
            }
}

TEST_CASE("v1 is smaller than meshoptimizer 0.18's v0 on smooth and sparse streams", "[meshopt_v1]") {
    for (const std::string kind : {"positions", "sparse", "floats"}) {
        const auto data = makeStream(kind, 5000, 8, 7);
        const auto v1 = encodeVertexStreamV1(data.data(), 5000, 8);
        std::vector<uint8_t> v0(meshopt_encodeVertexBufferBound(5000, 8));
        v0.resize(meshopt_encodeVertexBuffer(v0.data(), v0.size(), data.data(), 5000, 8));
        INFO(kind << ": v1 " << v1.size() << " bytes, v0 " << v0.size());
        CHECK(v1.size() < v0.size());
    }
}

TEST_CASE("v0 streams (meshoptimizer 0.18) decode as 0.18 decodes them", "[meshopt_v1]") {
    for (size_t stride : {4, 8, 12, 16, 32, 64})
        for (size_t count : {1, 17, 256, 300}) {
            const auto data = makeStream("positions", count, stride, uint32_t(stride + count));
            std::vector<uint8_t> v0(meshopt_encodeVertexBufferBound(count, stride));
            v0.resize(meshopt_encodeVertexBuffer(v0.data(), v0.size(), data.data(), count, stride));
            REQUIRE(v0[0] == 0xa0);
            std::vector<uint8_t> out;
            REQUIRE(decodeExact(out, count, stride, v0, v0.size()));
            CHECK(out == data);
        }
}

TEST_CASE("v1 corrupt streams: header, channel modes, truncation, lying counts", "[meshopt_v1]") {
    const size_t count = 300, stride = 8;
    const auto data = makeStream("positions", count, stride, 3);
    const auto enc = encodeVertexStreamV1(data.data(), count, stride);
    std::vector<uint8_t> out;
    auto refused = [&](std::vector<uint8_t> bytes, size_t n, const std::string& what) {
        auto rc = decodeExact(out, n, stride, bytes, bytes.size());
        REQUIRE_FALSE(rc);
        INFO(rc.error().message);
        CHECK(rc.error().kind == ErrorKind::Input);
        CHECK(rc.error().message.find(what) != std::string::npos);
    };
    for (uint8_t header : {0x00, 0xa2, 0xaf, 0xe1, 0xff}) {
        auto bad = enc;
        bad[0] = header;
        refused(bad, count, "header byte");
    }
    const size_t channelAt = enc.size() - stride / 4;
    for (uint8_t mode : {0x03, 0x0f, 0x10, 0x11, 0x23}) {  // undefined mode; rotation on modes 0 and 1
        auto bad = enc;
        bad[channelAt] = mode;
        refused(bad, count, "channel 0 has mode byte");
    }
    refused(std::vector<uint8_t>{}, count, "empty");
    refused(std::vector<uint8_t>{0xa1, 0, 0}, count, "fewer than its header");
    refused(enc, count + 16, "count (316) is more than it holds");   // one more group than stored
    refused(enc, count - 44, "less than it holds");                  // fewer groups: bytes left over
    refused(enc, count + 1000, "more than it holds");
    // Every shorter length: the tail is then read from the wrong place; any result but a crash or
    // an overread is acceptable, and the full length must be the only one that yields the data.
    for (size_t n = 0; n < enc.size(); ++n) {
        auto rc = decodeExact(out, count, stride, enc, n);
        if (rc) CHECK(out != data);
    }
    // Flipped bytes anywhere: decode or refuse, never crash.
    std::mt19937 rng(9);
    for (int trial = 0; trial < 2000; ++trial) {
        auto bad = enc;
        bad[rng() % bad.size()] ^= uint8_t(1 + rng() % 255);
        (void)decodeExact(out, count, stride, bad, bad.size());
    }
}

TEST_CASE("COLOR filter: YCoCg with K bits recovers RGBA, 8- and 16-bit", "[meshopt_v1]") {
    // 8-bit, K = 8: y = 100, co = 20, cg = -10 -> r = 130, g = 90, b = 90; alpha 0x80 | 0x3f -> a = 127 (0x7f)
    std::vector<uint8_t> px = {100, uint8_t(int8_t(20)), uint8_t(int8_t(-10)), 0x80 | 0x3f};
    decodeFilterColor(px.data(), 1, 4);
    CHECK(px == std::vector<uint8_t>{130, 90, 90, 127});
    // K = 6 (as = 63): y = 40 -> r = g = b = 40 * 255/63 = 161.9 -> 162; alpha 0x20 | 0x1f -> 63 -> 255
    px = {40, 0, 0, 0x20 | 0x1f};
    decodeFilterColor(px.data(), 1, 4);
    CHECK(px == std::vector<uint8_t>{162, 162, 162, 255});
    // 16-bit, K = 16: y = 30000, co = 1000, cg = 500 -> 30500, 30500, 28500; alpha 0x8000 | 0x7fff
    std::vector<uint16_t> w = {30000, 1000, 500, 0xffff};
    decodeFilterColor(reinterpret_cast<uint8_t*>(w.data()), 1, 8);
    CHECK(w == std::vector<uint16_t>{30500, 30500, 28500, 65535});
    px = {200, 100, 100, 0};  // alpha 0 says no K: invalid, decoded to zeros rather than undefined
    decodeFilterColor(px.data(), 1, 4);
    CHECK(px == std::vector<uint8_t>{0, 0, 0, 0});
}

namespace {

template <class T>
void put(std::vector<uint8_t>& b, T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof v);
}

using fixtures::base64;

// A triangle whose positions (3 x float VEC3) and indices are KHR_meshopt_compression views
// (vertex codec 1, index codec 1); `vertexStream` replaces the encoded positions when given.
json khrTriangle(const std::vector<uint8_t>* vertexStream = nullptr) {
    std::vector<uint8_t> plain;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(plain, f);
    std::vector<uint8_t> packed = vertexStream ? *vertexStream : encodeVertexStreamV1(plain.data(), 3, 12);
    const unsigned idx[3] = {0, 1, 2};
    meshopt_encodeIndexVersion(1);
    std::vector<uint8_t> tri(meshopt_encodeIndexBufferBound(3, 3));
    tri.resize(meshopt_encodeIndexBuffer(tri.data(), tri.size(), idx, 3));
    std::vector<uint8_t> bin = packed;
    bin.resize((bin.size() + 3) & ~size_t(3), 0);
    const size_t triAt = bin.size();
    bin.insert(bin.end(), tri.begin(), tri.end());
    const char* k = "KHR_meshopt_compression";
    return {{"asset", {{"version", "2.0"}}},
            {"extensionsUsed", {k}},
            {"extensionsRequired", {k}},
            {"buffers", {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}},
                         {{"byteLength", 48}, {"extensions", {{k, {{"fallback", true}}}}}}}},
            {"bufferViews",
             {{{"buffer", 1}, {"byteLength", 36}, {"byteStride", 12}, {"target", 34962},
               {"extensions", {{k, {{"buffer", 0}, {"byteLength", packed.size()}, {"byteStride", 12}, {"count", 3},
                                    {"mode", "ATTRIBUTES"}}}}}},
              {{"buffer", 1}, {"byteOffset", 36}, {"byteLength", 12}, {"target", 34963},
               {"extensions", {{k, {{"buffer", 0}, {"byteOffset", triAt}, {"byteLength", tri.size()},
                                    {"byteStride", 4}, {"count", 3}, {"mode", "TRIANGLES"}}}}}}}},
            {"accessors",
             {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
               {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
              {{"bufferView", 1}, {"componentType", 5125}, {"count", 3}, {"type", "SCALAR"}}}},
            {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
            {"nodes", {{{"mesh", 0}}}}};
}

Result<tinygltf::Model> parse(const json& doc) {
    Diagnostics diag;
    const std::string text = doc.dump();
    return parseModel(std::vector<uint8_t>(text.begin(), text.end()), "khr.gltf", diag, Limits{});
}

void refusedAt(const json& doc, const std::string& pointer, const std::string& what) {
    auto m = parse(doc);
    REQUIRE_FALSE(m);
    INFO(m.error().message);
    CHECK(m.error().kind == ErrorKind::Input);
    CHECK(m.error().message.rfind(pointer + ":", 0) == 0);
    CHECK(m.error().message.find(what) != std::string::npos);
}

}  // namespace

TEST_CASE("glTF reading: KHR_meshopt_compression views decode; corrupt ones name the bufferView", "[meshopt_v1]") {
    auto model = parse(khrTriangle());
    REQUIRE(model);
    int components = 0;
    auto pos = readAccessor(model.value(), 0, components);
    REQUIRE(pos);
    CHECK(pos.value() == std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    auto idx = readAccessor(model.value(), 1, components);
    REQUIRE(idx);
    CHECK(idx.value() == std::vector<float>{0, 1, 2});

    const std::string view0 = "/bufferViews/0/extensions/KHR_meshopt_compression";
    std::vector<float> plain = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    auto stream = encodeVertexStreamV1(reinterpret_cast<const uint8_t*>(plain.data()), 3, 12);
    auto bad = stream;
    bad[0] = 0xa7;
    refusedAt(khrTriangle(&bad), view0, "header byte is 0xa7");
    bad = stream;
    bad.back() = 0x05;  // the last channel's mode byte
    refusedAt(khrTriangle(&bad), view0, "mode byte 0x05");
    bad = stream;
    bad.insert(bad.end() - 24, uint8_t(0));  // a stray byte between the data and the 24-byte padded tail
    refusedAt(khrTriangle(&bad), view0, "left between the attribute data and the tail");
    bad.assign(stream.begin(), stream.begin() + 10);
    refusedAt(khrTriangle(&bad), view0, "fewer than its header");
    json doc = khrTriangle();
    doc["bufferViews"][0]["extensions"]["KHR_meshopt_compression"]["count"] = 4;  // count x stride then differs
    refusedAt(doc, view0, "differs from the bufferView's byteLength");
    doc = khrTriangle();
    doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = doc["bufferViews"][0]["extensions"]["KHR_meshopt_compression"];
    refusedAt(doc, "/bufferViews/0/extensions", "has both");
    doc = khrTriangle();
    doc["bufferViews"][0]["extensions"]["KHR_meshopt_compression"]["filter"] = "COLOR";
    refusedAt(doc, view0 + "/byteStride", "COLOR");
    // An EXT view's filter cannot be COLOR (KHR's own).
    doc = khrTriangle();
    auto& views = doc["bufferViews"];
    views[1]["extensions"]["KHR_meshopt_compression"]["mode"] = "INDICES";  // a triangle stream under INDICES
    refusedAt(doc, "/bufferViews/1/extensions/KHR_meshopt_compression", "INDICES stream's header byte is 0xe1");
}

TEST_CASE("meshoptCompressGlb with KHR: v1 streams, same bytes with 1 and 2 threads, decompresses", "[meshopt_v1]") {
    // A GLB with one vertex view (uint16 x4, 600 elements) and one index view, as gltf_write makes them.
    std::vector<uint8_t> bin = makeStream("positions", 600, 8, 5);
    for (unsigned i = 0; i < 600; ++i) put(bin, i);
    json doc = {{"asset", {{"version", "2.0"}}},
                {"buffers", {{{"byteLength", bin.size()}}}},
                {"bufferViews",
                 {{{"buffer", 0}, {"byteLength", 4800}, {"byteStride", 8}, {"target", 34962}},
                  {{"buffer", 0}, {"byteOffset", 4800}, {"byteLength", 2400}, {"target", 34963}}}},
                {"accessors",
                 {{{"bufferView", 0}, {"componentType", 5123}, {"count", 600}, {"type", "VEC3"},
                   {"min", {0, 0, 0}}, {"max", {65535, 65535, 65535}}},
                  {{"bufferView", 1}, {"componentType", 5125}, {"count", 600}, {"type", "SCALAR"}}}},
                {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
                {"nodes", {{{"mesh", 0}}}}};
    std::string text = doc.dump();
    text.resize((text.size() + 3) & ~size_t(3), ' ');
    std::vector<uint8_t> glb;
    auto u32 = [&](uint32_t v) { put(glb, v); };
    u32(0x46546C67); u32(2); u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
    u32(uint32_t(text.size())); u32(0x4E4F534A); glb.insert(glb.end(), text.begin(), text.end());
    u32(uint32_t(bin.size())); u32(0x004E4942); glb.insert(glb.end(), bin.begin(), bin.end());

    auto one = meshoptCompressGlb(glb, 1, MeshoptExtension::Khr);
    auto two = meshoptCompressGlb(glb, 2, MeshoptExtension::Khr);
    REQUIRE(one);
    REQUIRE(two);
    CHECK(one.value() == two.value());
    const std::string s(one.value().begin(), one.value().end());
    CHECK(s.find("KHR_meshopt_compression") != std::string::npos);
    CHECK(s.find("EXT_meshopt_compression") == std::string::npos);
    auto back = meshoptDecompressGlb(one.value());
    REQUIRE(back);
    const std::string plain(back.value().begin(), back.value().end());
    CHECK(plain.find("meshopt_compression") == std::string::npos);
    // The decoded BIN chunk holds the original vertex bytes then the indices (each view 4-aligned).
    const std::vector<uint8_t> tailBytes(back.value().end() - long(bin.size()), back.value().end());
    CHECK(tailBytes == bin);
    auto ext = meshoptCompressGlb(glb, 1, MeshoptExtension::Ext);
    REQUIRE(ext);
    CHECK(one.value().size() < ext.value().size());
}
