// Reading any glTF 2.0 file (ours or another tool's) for inspect and sample.
#include "gltf/gltf_model.hpp"
#include "gltf/target_names.hpp"
#include "gltf/glb.hpp"
#include "gltf/gltf_check.hpp"
#include "compress/draco_decode.hpp"
#include "compress/meshopt_decode.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <iterator>
#include <optional>
#include <string_view>
#include "io/input.hpp"
#include "io/json_input.hpp"

namespace fs = std::filesystem;

namespace morphkit {
namespace {

using uchar = unsigned char;

// Images are not decoded: inspect and sample only need their byte sizes.
bool keepImageUndecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                        const unsigned char*, int, void*) {
    return true;
}

double componentValue(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: return 0;
    }
}

Error accessorError(int accessor, const std::string& what) {
    return Error{ErrorKind::Input, "", 0, "accessor " + std::to_string(accessor) + ": " + what,
                 "run the Khronos glTF-Validator on the file"};
}

// Reads `count` elements of `components` values each from a bufferView; false when out of range.
bool readView(const tinygltf::Model& model, int viewIndex, size_t offset, size_t count, int components,
              int type, bool normalized, std::vector<double>& out) {
    if (viewIndex < 0 || size_t(viewIndex) >= model.bufferViews.size()) return false;
    const auto& view = model.bufferViews[size_t(viewIndex)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size()) return false;
    const auto& data = model.buffers[size_t(view.buffer)].data;
    const size_t csize = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(type)));
    const size_t stride = view.byteStride ? view.byteStride : csize * size_t(components);
    const size_t start = view.byteOffset + offset;
    if (count > 0 && (start + (count - 1) * stride + csize * size_t(components) > data.size() ||
                      offset + (count - 1) * stride + csize * size_t(components) > view.byteLength))
        return false;
    out.resize(count * size_t(components));
    for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < components; ++c)
            out[i * size_t(components) + size_t(c)] =
                componentValue(data.data() + start + i * stride + size_t(c) * csize, type, normalized);
    return true;
}

}  // namespace

std::string gltfJsonText(const std::vector<uint8_t>& b) {
    if (b.size() < 4 || std::memcmp(b.data(), "glTF", 4) != 0) return std::string(b.begin(), b.end());
    // Only the first chunk is looked at: `b` may be a GLB's first bytes only (EncodedFile::tail).
    if (b.size() < 20) return std::string();
    uint32_t length = 0, type = 0;
    std::memcpy(&length, b.data() + 12, 4);
    std::memcpy(&type, b.data() + 16, 4);
    if (type != 0x4E4F534Au || length > b.size() - 20) return std::string();  // "JSON"
    return std::string(reinterpret_cast<const char*>(b.data() + 20), length);
}

namespace {

using json = nlohmann::json;

// Percent-decoding of a URI reference (glTF 2.0: URIs are RFC 3986, so "%20" is a space).
std::optional<std::string> percentDecode(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] != '%') {
            out += uri[i];
            continue;
        }
        if (i + 2 >= uri.size() || !std::isxdigit(uchar(uri[i + 1])) || !std::isxdigit(uchar(uri[i + 2])))
            return std::nullopt;
        out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
        i += 2;
    }
    if (out.find('\0') != std::string::npos) return std::nullopt;
    return out;
}

// Base64 (standard or URL alphabet, '=' padding) of s[0, n): nullopt on any other character.
std::optional<std::vector<uint8_t>> base64Decode(const char* s, size_t n) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+' || c == '-') return 62;
        if (c == '/' || c == '_') return 63;
        return -1;
    };
    // Written into place, not pushed: a 200 MB URI decodes in a fraction of a second.
    std::vector<uint8_t> out(n / 4 * 3 + 3);
    size_t o = 0;
    uint32_t acc = 0;
    int bits = 0;
    size_t i = 0;
    for (; i < n && s[i] != '='; ++i) {
        const int v = value(s[i]);
        if (v < 0) return std::nullopt;
        acc = (acc << 6) | uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[o++] = uint8_t(acc >> bits);
        }
    }
    for (; i < n; ++i)
        if (s[i] != '=') return std::nullopt;
    out.resize(o);
    return out;
}
std::optional<std::vector<uint8_t>> base64Decode(const std::string& s, size_t from) {
    return base64Decode(s.data() + from, s.size() - from);
}

bool isDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// "http:", "file:" and other schemes: glTF allows them, we read only data: and relative paths.
bool hasScheme(const std::string& uri) {
    const size_t colon = uri.find(':');
    if (colon == std::string::npos || colon == 0) return false;
    for (size_t i = 0; i < colon; ++i)
        if (!std::isalnum(uchar(uri[i])) && uri[i] != '+' && uri[i] != '-' && uri[i] != '.') return false;
    return true;
}

std::string fileDirOf(const std::string& path) {
    const std::string dir = fs::path(path).parent_path().string();
    return dir.empty() ? "." : dir;
}

// A non-data URI named at `ptr`, percent-decoded and resolved under the folder policy.
Result<std::string> resolveUri(const std::string& uri, const std::string& ptr, const std::string& path,
                               const Limits& limits) {
    if (hasScheme(uri)) return pointerError(path, ptr, "'" + uri + "': only data: URIs and relative paths are read");
    const auto decoded = percentDecode(uri);
    if (!decoded || decoded->empty()) return pointerError(path, ptr, "'" + uri + "' is not a valid URI");
    auto resolved = resolveInside(*decoded, fileDirOf(path), fileDirOf(path), limits.allowOutsidePaths, path);
    if (!resolved) return pointerError(path, ptr, resolved.error().message);
    return resolved;
}

// Each buffer's bytes: the GLB BIN chunk, a data: URI, or a file beside the glTF (folder policy,
// regular files only, size bounded). A meshopt fallback buffer holds none.
// A buffer's base64 data: URI is decoded while the JSON is parsed (parseJsonDecodingBuffers), so the
// document never holds its text; the URI becomes this marker and the number of the decoded bytes.
const std::string kDecodedMarker = "morphkit-decoded-buffer:";

struct DecodedUris {
    std::vector<std::vector<uint8_t>> bytes;  // in the order the URIs appear
    bool forged = false;                      // the file itself holds the marker's text
};

std::optional<size_t> decodedIndex(const std::string& uri) {
    if (uri.compare(0, kDecodedMarker.size(), kDecodedMarker) != 0) return std::nullopt;
    return size_t(std::stoull(uri.substr(kDecodedMarker.size())));
}

// Where each /buffers/N/uri string of at least kSpliceBytes lies in the text: a structural scan
// (strings, objects, arrays; other tokens pass by). [begin, end) runs from its opening quote to just
// after its closing one. A text that is not valid JSON may give odd spans: the parse then fails on
// the text around them, and the error is found again on the original text (jsonSyntaxError).
constexpr size_t kSpliceBytes = 1 << 16;
struct Span {
    size_t begin, end;
};
std::vector<Span> bufferUriSpans(const uint8_t* t, size_t n) {
    struct Level {
        bool object;
        bool expectKey;
        std::string key;  // the member being read (keys over 16 bytes are kept as "")
    };
    std::vector<Level> stack;
    std::vector<Span> out;
    for (size_t i = 0; i < n; ++i) {
        const uint8_t c = t[i];
        if (c == '{' || c == '[') {
            stack.push_back(Level{c == '{', c == '{', ""});
        } else if (c == '}' || c == ']') {
            if (!stack.empty()) stack.pop_back();
        } else if (c == ':') {
            if (!stack.empty()) stack.back().expectKey = false;
        } else if (c == ',') {
            if (!stack.empty() && stack.back().object) stack.back().expectKey = true;
        } else if (c == '"') {
            const size_t begin = i++;
            // To the closing quote: one not preceded by an odd run of backslashes (memchr jumps).
            for (;;) {
                const void* q = i < n ? std::memchr(t + i, '"', n - i) : nullptr;
                if (!q) {
                    i = n;
                    break;
                }
                i = size_t(static_cast<const uint8_t*>(q) - t);
                size_t slashes = 0;
                while (slashes < i - begin - 1 && t[i - 1 - slashes] == '\\') ++slashes;
                if (slashes % 2 == 0) break;
                ++i;
            }
            if (i >= n) break;  // unterminated: the parse reports it
            const size_t length = i - begin - 1;
            if (!stack.empty() && stack.back().object && stack.back().expectKey) {
                stack.back().key = length <= 16 ? std::string(reinterpret_cast<const char*>(t) + begin + 1, length) : "";
            } else if (stack.size() == 3 && length >= kSpliceBytes && stack[0].object && stack[0].key == "buffers" &&
                       !stack[1].object && stack[2].object && stack[2].key == "uri") {
                out.push_back(Span{begin, i + 1});
            }
        }
    }
    return out;
}

// The text with the spans cut out and markers in their place, read through an iterator: nlohmann
// lexes it without a copy of the text being made.
class SplicedText {
public:
    struct Piece {
        const char* data;
        size_t size;
    };
    class Iterator {
    public:
        using iterator_category = std::forward_iterator_tag;
        using value_type = char;
        using difference_type = std::ptrdiff_t;
        using pointer = const char*;
        using reference = const char&;
        Iterator(const std::vector<Piece>* pieces, size_t piece) : pieces_(pieces), piece_(piece) { skipEmpty(); }
        reference operator*() const { return (*pieces_)[piece_].data[offset_]; }
        Iterator& operator++() {
            if (++offset_ == (*pieces_)[piece_].size) ++piece_, offset_ = 0, skipEmpty();
            return *this;
        }
        Iterator operator++(int) {
            Iterator before = *this;
            ++*this;
            return before;
        }
        bool operator==(const Iterator& o) const { return piece_ == o.piece_ && offset_ == o.offset_; }
        bool operator!=(const Iterator& o) const { return !(*this == o); }

    private:
        void skipEmpty() {
            while (piece_ < pieces_->size() && (*pieces_)[piece_].size == 0) ++piece_;
        }
        const std::vector<Piece>* pieces_;
        size_t piece_;
        size_t offset_ = 0;
    };
    SplicedText(const uint8_t* text, size_t size, const std::vector<Span>& spans, const std::vector<std::string>& markers) {
        const char* t = reinterpret_cast<const char*>(text);
        size_t at = 0;
        for (size_t k = 0; k < spans.size(); ++k) {
            pieces_.push_back({t + at, spans[k].begin - at});
            pieces_.push_back({markers[k].data(), markers[k].size()});
            at = spans[k].end;
        }
        pieces_.push_back({t + at, size - at});
    }
    Iterator begin() const { return Iterator(&pieces_, 0); }
    Iterator end() const { return Iterator(&pieces_, pieces_.size()); }

private:
    std::vector<Piece> pieces_;
};

// nlohmann's DOM of the text, except that large /buffers/N/uri base64 data: URIs are decoded from the
// text where it lies and the DOM gets a short marker instead: a 200 MB .gltf then costs its bytes
// and the decoded bytes, not also the lexer's copy, a DOM string and a spec copy (it took 1.6 GB and
// 18-40 s). A URI that is not valid base64 stays as it is, for the usual checks and their errors.
json parseJsonDecodingBuffers(const uint8_t* text, size_t size, DecodedUris* decoded) {
    // A file holding the marker's own text could pass a string of its own for a decoded buffer.
    if (decoded) {
        decoded->forged = std::search(text, text + size, kDecodedMarker.begin(), kDecodedMarker.end()) != text + size;
        if (decoded->forged) return json::parse(text, text + size, nullptr, false);
    }
    std::vector<Span> spans;
    std::vector<std::string> markers;
    for (const Span& span : bufferUriSpans(text, size)) {
        if (!decoded) {  // the JSON alone: the URI's text is not wanted
            spans.push_back(span);
            markers.push_back("\"data:,\"");
            continue;
        }
        const char* uri = reinterpret_cast<const char*>(text) + span.begin + 1;
        const size_t length = span.end - span.begin - 2;
        const std::string_view head(uri, std::min<size_t>(length, 256));
        const size_t comma = head.find(',');
        if (head.compare(0, 5, "data:") != 0 || comma == std::string_view::npos || comma < 12 ||
            head.compare(comma - 7, 7, ";base64") != 0)
            continue;
        auto bytes = base64Decode(uri + comma + 1, length - comma - 1);
        if (!bytes) continue;
        decoded->bytes.push_back(std::move(*bytes));
        spans.push_back(span);
        markers.push_back("\"" + kDecodedMarker + std::to_string(decoded->bytes.size() - 1) + "\"");
    }
    if (spans.empty()) return json::parse(text, text + size, nullptr, false);
    const SplicedText spliced(text, size, spans, markers);
    return json::parse(spliced.begin(), spliced.end(), nullptr, false);
}

// Where the JSON breaks, by a second pass that builds nothing (only on the error path): the line and
// column, as the timeline reader gives them.
Error jsonSyntaxError(const uint8_t* text, size_t size, const std::string& path) {
    struct Where : nlohmann::json_sax<json> {
        size_t byte = 0;
        std::string what;
        bool null() override { return true; }
        bool boolean(bool) override { return true; }
        bool number_integer(number_integer_t) override { return true; }
        bool number_unsigned(number_unsigned_t) override { return true; }
        bool number_float(number_float_t, const string_t&) override { return true; }
        bool string(string_t&) override { return true; }
        bool binary(binary_t&) override { return true; }
        bool start_object(std::size_t) override { return true; }
        bool key(string_t&) override { return true; }
        bool end_object() override { return true; }
        bool start_array(std::size_t) override { return true; }
        bool end_array() override { return true; }
        bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
            byte = position, what = e.what();
            return false;
        }
    } where;
    json::sax_parse(text, text + size, &where);
    // nlohmann reports the byte after the bad token, as the timeline reader's lineColumn expects.
    const auto [line, column] =
        jsonin::lineColumn(reinterpret_cast<const char*>(text), size, where.byte > 0 ? where.byte - 1 : 0);
    if (const size_t at = where.what.find(": syntax error"); at != std::string::npos) where.what = where.what.substr(at + 2);
    if (where.what.empty()) where.what = "it does not parse";
    return Error{ErrorKind::Input, path, line, "column " + std::to_string(column) + ": not valid JSON: " + where.what,
                 "fix the JSON syntax (a .gltf file is JSON), or check the file with the Khronos glTF-Validator"};
}

Result<std::vector<std::vector<uint8_t>>> loadBuffers(const std::vector<BufferSpec>& specs, std::vector<uint8_t> bin,
                                                      bool glb, const std::string& path, const Limits& limits,
                                                      std::vector<std::string>& files, DecodedUris& decoded) {
    std::vector<std::vector<uint8_t>> out;
    for (size_t i = 0; i < specs.size(); ++i) {
        const BufferSpec& spec = specs[i];
        const std::string ptr = "/buffers/" + std::to_string(i);
        std::vector<uint8_t> data;
        if (spec.hasUri && decodedIndex(spec.uri)) {
            data = std::move(decoded.bytes.at(*decodedIndex(spec.uri)));
        } else if (spec.hasUri && isDataUri(spec.uri)) {
            const size_t comma = spec.uri.find(',');
            if (comma == std::string::npos || comma < 12 || spec.uri.compare(comma - 7, 7, ";base64") != 0)
                return pointerError(path, ptr + "/uri", "only base64 data: URIs are supported");
            auto small = base64Decode(spec.uri, comma + 1);  // under 64 KiB: parsed as JSON text
            if (!small) return pointerError(path, ptr + "/uri", "the data: URI is not valid base64");
            data = std::move(*small);
        } else if (spec.hasUri) {
            auto file = resolveUri(spec.uri, ptr + "/uri", path, limits);
            if (!file) return file.error();
            auto bytes = readInputFile(file.value(), limits.maxInputBytes);
            if (!bytes) return pointerError(path, ptr + "/uri", file.value() + " " + bytes.error().message);
            data = std::move(bytes.value());
            files.push_back(file.value());
        } else if (glb && i == 0) {
            data = std::move(bin);
        } else if (!spec.fallback) {
            return pointerError(path, ptr, glb ? "has no uri and is not the GLB's first buffer"
                                               : "has no uri (a .gltf keeps its buffers in files or data: URIs)");
        }
        if (!spec.fallback && data.size() < spec.byteLength)
            return pointerError(path, ptr, "holds " + std::to_string(data.size()) + " bytes, its byteLength says " +
                                               std::to_string(spec.byteLength));
        out.push_back(std::move(data));
    }
    return out;
}

void align4(std::vector<uint8_t>& b) { b.resize((b.size() + 3) & ~size_t(3), 0); }

// Appends `bytes` to the single buffer as a new bufferView; returns its index.
size_t appendView(json& doc, std::vector<uint8_t>& bin, const std::vector<uint8_t>& bytes) {
    align4(bin);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
    bin.insert(bin.end(), bytes.begin(), bytes.end());
    return doc["bufferViews"].size() - 1;
}

// Every buffer into one (4-byte aligned, views re-based), every meshopt view decoded into it; what
// tinygltf then reads is a plain single-buffer GLB. `budget`: bytes decoding may add in all.
Result<std::vector<uint8_t>> joinBuffers(json& doc, const std::vector<std::vector<uint8_t>>& buffers,
                                         uint64_t& budget, const std::string& path) {
    std::vector<uint8_t> bin;
    std::vector<uint64_t> base;
    for (const auto& b : buffers) {
        align4(bin);
        base.push_back(bin.size());
        bin.insert(bin.end(), b.begin(), b.end());
    }
    if (!doc.contains("bufferViews")) return bin;
    for (size_t v = 0; v < doc["bufferViews"].size(); ++v) {
        json& view = doc["bufferViews"][v];
        const char* name = meshoptExtensionOf(view);  // EXT_ or KHR_meshopt_compression, checked: gltf_check.cpp
        const std::string ptr = "/bufferViews/" + std::to_string(v) + "/extensions/" + (name ? name : "");
        if (!name) {
            view["byteOffset"] = base[view["buffer"].get<size_t>()] + view.value("byteOffset", uint64_t(0));
            view["buffer"] = 0;
            continue;
        }
        const json& ext = view["extensions"][name];
        const MeshoptExtension which =
            std::string(name) == "KHR_meshopt_compression" ? MeshoptExtension::Khr : MeshoptExtension::Ext;
        const uint64_t count = ext["count"].get<uint64_t>(), stride = ext["byteStride"].get<uint64_t>();
        const uint64_t bytes = count * stride;  // checked: no overflow, equals the view's byteLength
        if (bytes > budget)
            return pointerError(path, ptr, "decodes to " + std::to_string(bytes) + " bytes, more than the " +
                                               std::to_string(budget) + " still allowed (docs/gltf-reading.md)");
        budget -= bytes;
        const size_t src = size_t(base[ext["buffer"].get<size_t>()] + ext.value("byteOffset", uint64_t(0)));
        std::vector<uint8_t> out(static_cast<size_t>(bytes));
        auto rc = meshoptDecodeView(out.data(), count, stride, ext["mode"].get<std::string>(),
                                    ext.value("filter", "NONE"), bin.data() + src, ext["byteLength"].get<size_t>(),
                                    which);
        if (!rc) return pointerError(path, ptr, rc.error().message);
        align4(bin);
        view["buffer"] = 0;
        view["byteOffset"] = bin.size();
        bin.insert(bin.end(), out.begin(), out.end());
        view["extensions"].erase(name);
        if (view["extensions"].empty()) view.erase("extensions");
    }
    return bin;
}

int componentsOfType(const std::string& type) {
    return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" || type == "MAT2" ? 4
           : type == "MAT3" ? 9 : 16;
}

// One KHR_draco_mesh_compression primitive decoded into new views of the single buffer, its
// accessors pointed at them. The extension object stays (inspect lists it); tinygltf's own Draco
// path is compiled out (tinygltf_impl.cpp).
Result<Unit> decodeDraco(json& doc, const json& prim, const std::string& ptr, std::vector<uint8_t>& bin,
                         uint64_t& budget, const std::string& path) {
    const json& ext = prim["extensions"]["KHR_draco_mesh_compression"];  // checked: gltf_check.cpp
    const json& view = doc["bufferViews"][ext["bufferView"].get<size_t>()];
    json& accessors = doc["accessors"];
    std::vector<DracoAttributeRequest> requests;
    std::vector<size_t> targets;
    for (auto it = ext["attributes"].begin(); it != ext["attributes"].end(); ++it) {
        const size_t a = prim["attributes"][it.key()].get<size_t>();
        requests.push_back({it.value().get<uint32_t>(), accessors[a]["componentType"].get<int>(),
                            componentsOfType(accessors[a]["type"].get<std::string>())});
        targets.push_back(a);
    }
    int indexBytes = 0;
    const size_t indices = prim.value("indices", size_t(-1));
    if (indices != size_t(-1)) {
        const int ct = accessors[indices]["componentType"].get<int>();
        indexBytes = ct == 5121 ? 1 : ct == 5123 ? 2 : ct == 5125 ? 4 : 0;
        if (indexBytes == 0 || accessors[indices]["type"] != "SCALAR")
            return pointerError(path, "/accessors/" + std::to_string(indices), "Draco indices must be unsigned SCALAR");
    }
    const size_t start = view["byteOffset"].get<size_t>(), length = view["byteLength"].get<size_t>();
    auto decoded = dracoDecode(bin.data() + start, length, indexBytes, requests, budget);
    if (!decoded) return pointerError(path, ptr, decoded.error().message);
    const DracoDecoded& d = decoded.value();
    for (size_t r = 0; r < targets.size(); ++r)
        if (accessors[targets[r]]["count"].get<uint64_t>() != d.points)
            return pointerError(path, ptr, "decodes to " + std::to_string(d.points) + " points, but accessor " +
                                               std::to_string(targets[r]) + " has count " +
                                               accessors[targets[r]]["count"].dump());
    if (indexBytes && accessors[indices]["count"].get<uint64_t>() != d.faces * 3)
        return pointerError(path, ptr, "decodes to " + std::to_string(d.faces * 3) + " indices, but accessor " +
                                           std::to_string(indices) + " has count " + accessors[indices]["count"].dump());
    uint64_t used = d.indices.size();
    for (const auto& a : d.attributes) used += a.size();
    budget -= std::min(budget, used);
    auto point = [&](size_t accessor, const std::vector<uint8_t>& bytes) {
        accessors[accessor]["bufferView"] = appendView(doc, bin, bytes);
        accessors[accessor]["byteOffset"] = 0;
    };
    if (indexBytes) point(indices, d.indices);
    for (size_t r = 0; r < targets.size(); ++r) point(targets[r], d.attributes[r]);
    return Unit{};
}

Result<Unit> decodeAllDraco(json& doc, std::vector<uint8_t>& bin, uint64_t& budget, const std::string& path) {
    if (!doc.contains("meshes")) return Unit{};
    const json meshes = doc["meshes"];  // a copy: decodeDraco appends to doc's views and accessors
    for (size_t m = 0; m < meshes.size(); ++m) {
        const json& prims = meshes[m]["primitives"];
        for (size_t p = 0; p < prims.size(); ++p)
            if (prims[p].contains("extensions") && prims[p]["extensions"].contains("KHR_draco_mesh_compression"))
                if (auto r = decodeDraco(doc, prims[p],
                                         "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p) +
                                             "/extensions/KHR_draco_mesh_compression",
                                         bin, budget, path);
                    !r)
                    return r.error();
    }
    return Unit{};
}

// Images are never decoded nor read; an external one must still resolve inside the folder (the
// same policy as buffers), and one that is missing is a warning.
Result<Unit> checkImageUris(const json& doc, const std::string& path, const Limits& limits, Diagnostics& diag) {
    if (!doc.contains("images")) return Unit{};
    for (size_t i = 0; i < doc["images"].size(); ++i) {
        const std::string uri = doc["images"][i].value("uri", "");
        if (uri.empty() || isDataUri(uri)) continue;
        auto file = resolveUri(uri, "/images/" + std::to_string(i) + "/uri", path, limits);
        if (!file) return file.error();
        std::error_code ec;
        if (!fs::is_regular_file(file.value(), ec))
            diag.warnings.push_back({path, 0, "image " + std::to_string(i) + " ('" + uri + "') is not a file here"});
    }
    return Unit{};
}

// tinygltf never touches the file system: every buffer is in memory by the time it parses, and
// external images are compiled out (TINYGLTF_NO_EXTERNAL_IMAGE). These callbacks make sure of it.
bool noFileExists(const std::string&, void*) { return false; }
std::string noExpand(const std::string& p, void*) { return p; }
bool noRead(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
    if (err) *err = "morphkit reads a glTF file's external files itself";
    return false;
}
bool noWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

Result<tinygltf::Model> loadWithTinygltf(const std::vector<uint8_t>& glb, const std::string& path, Diagnostics& diag) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepImageUndecoded, nullptr);
    loader.SetFsCallbacks(tinygltf::FsCallbacks{noFileExists, noExpand, noRead, noWrite, nullptr});
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, glb.data(), unsigned(glb.size()), "");
    if (!warn.empty()) {
        while (!warn.empty() && warn.back() == '\n') warn.pop_back();
        diag.warnings.push_back({path, 0, warn});
    }
    if (!ok) {
        while (!err.empty() && err.back() == '\n') err.pop_back();
        return Error{ErrorKind::Input, path, 0, "not a readable glTF 2.0 file: " + err,
                     "check the file with the Khronos glTF-Validator"};
    }
    return model;
}

uint64_t bufferBytes(const tinygltf::Model& model) {
    uint64_t total = 0;
    for (const auto& b : model.buffers) total += b.data.size();
    return total;
}

// The JSON and buffers of a .glb or .gltf, every part checked (parseModel and the editing
// commands' readRawGltf share it); nothing decoded yet.
Result<RawGltf> readChecked(const std::vector<uint8_t>& b, const std::string& path, Diagnostics& diag,
                            const Limits& limits) {
    const bool glb = b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0;
    std::string glbJson;  // a .gltf is parsed where it lies: its text can be hundreds of MB
    std::vector<uint8_t> bin;
    if (glb) {
        auto chunks = splitGlb(b);
        if (!chunks) return Error{ErrorKind::Input, path, 0, chunks.error().message, "the file is damaged or truncated"};
        glbJson = std::move(chunks.value().json);
        bin = chunks.value().binCopy();
    }
    const uint8_t* text = glb ? reinterpret_cast<const uint8_t*>(glbJson.data()) : b.data();
    const size_t textSize = glb ? glbJson.size() : b.size();
    if (auto depth = checkJsonDepth(reinterpret_cast<const char*>(text), textSize, limits.maxJsonDepth, path); !depth)
        return depth.error();
    RawGltf raw;
    raw.glb = glb;
    DecodedUris decoded;
    raw.doc = parseJsonDecodingBuffers(text, textSize, &decoded);
    if (raw.doc.is_discarded()) return jsonSyntaxError(text, textSize, path);
    if (decoded.forged)
        return Error{ErrorKind::Input, path, 0, "holds the text '" + kDecodedMarker + "', which morphkit reserves",
                     "it marks buffers decoded while the file is read; rename that string"};
    auto specs = checkTopLevel(raw.doc, path);
    if (!specs) return specs.error();
    auto buffers = loadBuffers(specs.value(), std::move(bin), glb, path, limits, raw.files, decoded);
    if (!buffers) return buffers.error();
    std::vector<uint64_t> present;
    for (const auto& d : buffers.value()) present.push_back(d.size());
    if (auto ok = checkDocument(raw.doc, specs.value(), present, path); !ok) return ok.error();
    if (auto ok = checkImageUris(raw.doc, path, limits, diag); !ok) return ok.error();
    raw.specs = std::move(specs.value());
    raw.buffers = std::move(buffers.value());
    return raw;
}

// The model of a checked document: buffers joined into one, Draco and meshopt decoded, read by
// tinygltf. `release`, when given, is `buffers` itself, freed once joined (parseModel owns them;
// an edit keeps its own).
Result<tinygltf::Model> modelOf(json doc, const std::vector<std::vector<uint8_t>>& buffers, uint64_t fileBytes,
                                const std::string& path, Diagnostics& diag, const Limits& limits,
                                std::vector<std::vector<uint8_t>>* release) {
    uint64_t presentTotal = fileBytes;
    for (const auto& d : buffers) presentTotal += d.size();
    // Decoders may expand data: at most kMaxExpansion times the bytes the file brings, and never
    // beyond the input size limit. meshopt's version 0 codec cannot beat about 64:1; version 1
    // (KHR_meshopt_compression) reaches 1024:1 on an all-zero stride-4 stream, but a whole file
    // stays far below 128:1 (the ICT rig with KHR: 6.9:1).
    constexpr uint64_t kMaxExpansion = 128, kSlack = uint64_t(1) << 20;
    uint64_t budget = std::min<uint64_t>(limits.maxInputBytes, presentTotal * kMaxExpansion + kSlack);
    auto joined = joinBuffers(doc, buffers, budget, path);
    if (!joined) return joined.error();
    if (release) release->clear();
    if (auto ok = decodeAllDraco(doc, joined.value(), budget, path); !ok) return ok.error();
    doc.erase("buffers");
    if (!joined.value().empty()) doc["buffers"] = json::array({json{{"byteLength", joined.value().size()}}});
    for (const char* list : {"extensionsUsed", "extensionsRequired"})
        if (doc.contains(list)) {
            json kept = json::array();
            for (const auto& e : doc[list])
                if (e != "EXT_meshopt_compression" && e != "KHR_meshopt_compression") kept.push_back(e);
            doc[list] = kept;
        }
    // tinygltf requires a channel target's "node" and drops a channel without one; a
    // KHR_animation_pointer target has none (the pointer names it): -1 keeps the channel, its
    // pointer in target_extensions, and out of every reader that follows a node (docs/pointer.md).
    if (doc.contains("animations"))
        for (auto& anim : doc["animations"])
            for (auto& ch : anim["channels"])
                if (ch["target"].value("path", "") == "pointer" && !ch["target"].contains("node")) ch["target"]["node"] = -1;
    auto model = loadWithTinygltf(writeGlb(doc, std::move(joined.value())), path, diag);
    if (!model) return model.error();
    const uint64_t maxZero = bufferBytes(model.value());
    for (size_t a = 0; a < model.value().accessors.size(); ++a)
        if (auto ok = checkModelAccessor(model.value(), a, maxZero, path); !ok) return ok.error();
    return model;
}

Result<tinygltf::Model> parseChecked(const std::vector<uint8_t>& b, const std::string& path, Diagnostics& diag,
                                     const Limits& limits, std::vector<std::string>* files) {
    auto raw = readChecked(b, path, diag, limits);
    if (!raw) return raw.error();
    if (files) *files = raw.value().files;
    return modelOf(std::move(raw.value().doc), raw.value().buffers, b.size(), path, diag, limits, &raw.value().buffers);
}

}  // namespace

namespace {

// Every member is type-checked first; this is a backstop so that a missed one is still an input
// error rather than an internal one.
template <class Read>
auto typeChecked(const std::string& path, Read read) -> decltype(read()) {
    try {
        return read();
    } catch (const nlohmann::json::exception& e) {
        return Error{ErrorKind::Input, path, 0, std::string("unexpected JSON member type: ") + e.what(),
                     "check the file with the Khronos glTF-Validator"};
    }
}

}  // namespace

Result<tinygltf::Model> parseModel(const std::vector<uint8_t>& b, const std::string& path, Diagnostics& diag,
                                   const Limits& limits, std::vector<std::string>* externalFiles) {
    return typeChecked(path, [&] { return parseChecked(b, path, diag, limits, externalFiles); });
}

Result<tinygltf::Model> modelOfRaw(const RawGltf& raw, uint64_t fileBytes, const std::string& path, Diagnostics& diag,
                                   const Limits& limits) {
    return typeChecked(path, [&] { return modelOf(raw.doc, raw.buffers, fileBytes, path, diag, limits, nullptr); });
}

Result<RawGltf> readRawGltf(const std::vector<uint8_t>& b, const std::string& path, Diagnostics& diag,
                            const Limits& limits) {
    return typeChecked(path, [&] { return readChecked(b, path, diag, limits); });
}

Result<std::string> resolveGltfUri(const std::string& uri, const std::string& pointer, const std::string& path,
                                   const Limits& limits) {
    return resolveUri(uri, pointer, path, limits);
}

namespace {

// Each external (non-data:) URI of buffers and images, once, with the pointer of its first use.
std::vector<std::pair<std::string, std::string>> externalUris(const json& doc) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const char* list : {"buffers", "images"}) {
        if (!doc.contains(list) || !doc[list].is_array()) continue;
        for (size_t i = 0; i < doc[list].size(); ++i) {
            const json& item = doc[list][i];
            if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
            const std::string uri = item["uri"].get<std::string>();
            if (uri.empty() || isDataUri(uri)) continue;
            bool seen = false;
            for (const auto& u : out) seen = seen || u.first == uri;
            if (!seen) out.emplace_back(uri, std::string("/") + list + "/" + std::to_string(i) + "/uri");
        }
    }
    return out;
}

}  // namespace

Result<GltfBundle> readGltfBundle(const std::string& path, const Limits& limits, Diagnostics& diag,
                                  uint64_t maxTotalBytes) {
    // The budget is asked before each file is read, so a file too large costs no memory.
    uint64_t total = 0;
    bool overBudget = false;
    auto admit = [&](const std::string& file, const std::string& pointer) {
        return [&, file, pointer](uint64_t size) -> Result<Unit> {
            if (size <= maxTotalBytes - std::min(total, maxTotalBytes)) return total += size, Unit{};
            overBudget = true;
            const std::string what = pointer.empty() ? "is " + std::to_string(size) + " bytes"
                                                     : pointer + ": " + file + " brings the file and what it names to " +
                                                           std::to_string(total + size) + " bytes";
            return Error{ErrorKind::Input, path, 0,
                         what + ", more than the " + std::to_string(maxTotalBytes) +
                             " bytes validate hands the validator at once (it holds about three copies in memory)",
                         "if the machine has about four times that memory, raise the limit with {maxValidateBytes} "
                         "(docs/limits.md)"};
        };
    };
    auto bytes = readGltfInput(path, limits.maxInputBytes, diag, admit(path, ""));
    if (!bytes) return bytes.error();
    GltfBundle bundle;
    bundle.path = path;
    bundle.bytes = std::move(bytes.value());
    std::string text;
    if (bundle.bytes.size() >= 4 && std::memcmp(bundle.bytes.data(), "glTF", 4) == 0) {
        auto chunks = splitGlb(bundle.bytes);
        if (!chunks) return bundle;  // the validator says what is wrong with the GLB
        text = std::move(chunks.value().json);
    } else {
        text.assign(bundle.bytes.begin(), bundle.bytes.end());
    }
    if (auto depth = checkJsonDepth(text.data(), text.size(), limits.maxJsonDepth, path); !depth) return depth.error();
    const json doc = json::parse(text, nullptr, false);
    if (!doc.is_object()) return bundle;  // no URIs to read; the validator reports the syntax
    for (const auto& [uri, pointer] : externalUris(doc)) {
        GltfResource r;
        r.uri = uri, r.pointer = pointer;
        auto file = resolveUri(uri, pointer, path, limits);
        if (file) {
            auto data = readInputFile(file.value(), limits.maxInputBytes, admit(file.value(), pointer));
            if (data) r.bytes = std::move(data.value());
            else if (overBudget) return data.error();  // not the validator's to judge: the file is too large to send
            else r.refused = pointerError(path, pointer, file.value() + " " + data.error().message);
        } else {
            r.refused = file.error();
        }
        if (r.refused) {
            r.refused->advice = "only regular files inside the glTF file's folder, each within the input size limit, "
                                "are read (docs/limits.md): move the file beside it";
            bundle.refusedCount++;
        }
        bundle.resources.push_back(std::move(r));
    }
    return bundle;
}

std::optional<std::vector<uint8_t>> decodeDataUri(const std::string& uri) {
    if (!isDataUri(uri)) return std::nullopt;
    const size_t comma = uri.find(',');
    if (comma == std::string::npos || comma < 12 || uri.compare(comma - 7, 7, ";base64") != 0) return std::nullopt;
    return base64Decode(uri, comma + 1);
}

Result<tinygltf::Model> loadModel(const std::string& path, Diagnostics& diag, const Limits& limits,
                                  std::vector<std::string>* externalFiles) {
    auto bytes = readGltfInput(path, limits.maxInputBytes, diag);
    if (!bytes) return bytes.error();
    return parseModel(std::move(bytes.value()), path, diag, limits, externalFiles);
}

Result<std::vector<float>> readAccessor(const tinygltf::Model& model, int index, int& components) {
    if (index < 0 || size_t(index) >= model.accessors.size()) return accessorError(index, "does not exist");
    // The bounds first, on any model (parseModel checked its own already; this costs one pass over
    // the sparse indices): every size below is then known to fit in the bytes that exist.
    if (auto ok = checkModelAccessor(model, size_t(index), bufferBytes(model), ""); !ok) return ok.error();
    const auto& acc = model.accessors[size_t(index)];
    components = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
    if (components <= 0 || tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType)) <= 0)
        return accessorError(index, "has an unknown type");
    std::vector<double> values(acc.count * size_t(components), 0.0);  // no bufferView: zeros
    if (acc.bufferView >= 0 && !readView(model, acc.bufferView, acc.byteOffset, acc.count, components,
                                         acc.componentType, acc.normalized, values))
        return accessorError(index, "reaches past its bufferView or buffer");
    if (acc.sparse.isSparse) {
        std::vector<double> idx, val;
        const size_t n = size_t(acc.sparse.count);
        if (!readView(model, acc.sparse.indices.bufferView, size_t(acc.sparse.indices.byteOffset), n, 1,
                      acc.sparse.indices.componentType, false, idx) ||
            !readView(model, acc.sparse.values.bufferView, size_t(acc.sparse.values.byteOffset), n, components,
                      acc.componentType, acc.normalized, val))
            return accessorError(index, "sparse data reaches past its bufferView");
        for (size_t i = 0; i < n; ++i) {
            const size_t at = size_t(idx[i]);
            if (at >= acc.count) return accessorError(index, "sparse index out of range");
            for (int c = 0; c < components; ++c)
                values[at * size_t(components) + size_t(c)] = val[i * size_t(components) + size_t(c)];
        }
    }
    return std::vector<float>(values.begin(), values.end());
}

std::vector<std::string> targetNamesOf(const tinygltf::Mesh& mesh, size_t count) {
    std::vector<std::string> names;
    const bool listed = mesh.extras.Has("targetNames") && mesh.extras.Get("targetNames").IsArray() &&
                        mesh.extras.Get("targetNames").ArrayLen() == count;
    for (size_t i = 0; i < count; ++i) {
        const tinygltf::Value v = listed ? mesh.extras.Get("targetNames").Get(int(i)) : tinygltf::Value();
        const bool named = v.IsString() && !v.Get<std::string>().empty();
        names.push_back(named ? v.Get<std::string>() : unnamedTargetName(i));
    }
    return names;
}

nlohmann::json gltfJsonOnly(const std::vector<uint8_t>& b) {
    const uint8_t* text = b.data();
    size_t size = b.size();
    if (b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0) {  // the first chunk, as gltfJsonText
        uint32_t length = 0, type = 0;
        if (b.size() < 20) return json(json::value_t::discarded);
        std::memcpy(&length, b.data() + 12, 4);
        std::memcpy(&type, b.data() + 16, 4);
        if (type != 0x4E4F534Au || length > b.size() - 20) return json(json::value_t::discarded);
        text = b.data() + 20, size = length;
    }
    return parseJsonDecodingBuffers(text, size, nullptr);
}

}  // namespace morphkit
