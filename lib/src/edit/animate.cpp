// `animate`: new weight clips for a mesh of an existing glTF file, everything else kept as written.
#include "edit/edit_doc.hpp"
#include "gltf/pointer_read.hpp"

#include <algorithm>
#include <set>

namespace morphkit {
namespace {

using json = nlohmann::json;

const char* samplerMode(Interpolation i) {
    return i == Interpolation::Step ? "STEP" : i == Interpolation::Linear ? "LINEAR" : "CUBICSPLINE";
}

// ClipMerge::Replace: every weights channel (and KHR_animation_pointer channel on their weights) on `nodes` leaves its animation, samplers no channel
// uses any more go too, and an animation left without channels is dropped. Returns the names dropped.
std::vector<std::string> removeWeightChannels(json& doc, const std::set<int>& nodes, size_t& channelsRemoved) {
    std::vector<std::string> dropped;
    if (!doc.contains("animations")) return dropped;
    json kept = json::array();
    for (size_t a = 0; a < doc["animations"].size(); ++a) {
        json anim = doc["animations"][a];
        json channels = json::array();
        for (const json& ch : anim["channels"]) {
            const json& t = ch["target"];
            const auto pointer = channelPointer(t);  // KHR_animation_pointer on one of the nodes' weights
            const auto wp = pointer ? parseWeightPointer(*pointer) : std::nullopt;
            const bool ours = (t.value("path", "") == "weights" && t.contains("node") && nodes.count(t["node"].get<int>())) ||
                              (wp && nodes.count(int(wp->node)));
            if (ours) ++channelsRemoved;
            else channels.push_back(ch);
        }
        if (channels.empty()) {
            dropped.push_back(anim.value("name", "animation" + std::to_string(a)));
            continue;
        }
        if (channels.size() != anim["channels"].size()) {  // renumber the samplers still used
            std::map<int, int> newIndex;
            json samplers = json::array();
            for (json& ch : channels) {
                const int s = ch["sampler"].get<int>();
                if (!newIndex.count(s)) {
                    newIndex[s] = int(samplers.size());
                    samplers.push_back(anim["samplers"][size_t(s)]);
                }
                ch["sampler"] = newIndex[s];
            }
            anim["samplers"] = samplers;
            anim["channels"] = channels;
        }
        kept.push_back(anim);
    }
    if (kept.empty()) doc.erase("animations");
    else doc["animations"] = kept;
    return dropped;
}

// A per-target clip (docs/pointer.md): per channel one sampler, and a KHR_animation_pointer
// channel on each node that instances the mesh.
Result<Unit> addPointerAnimation(EditDoc& d, const Clip& clip, size_t n, const std::vector<int>& nodes) {
    const bool cubic = clip.interpolation == Interpolation::CubicSpline;
    json anim{{"name", clip.name}, {"samplers", json::array()}, {"channels", json::array()}};
    for (const ClipChannel& ch : clip.channels) {
        const size_t keys = ch.times.size();
        if (ch.target >= n || keys == 0 || ch.values.size() != keys ||
            (cubic && (ch.inTangents.size() != keys || ch.outTangents.size() != keys)))
            return Error{ErrorKind::Usage, "", 0, "clip '" + clip.name + "': a channel does not fit the mesh",
                         "the mesh has " + std::to_string(n) + " targets; each channel one value per key"};
        std::vector<float> output;
        for (size_t k = 0; k < keys; ++k) {
            if (cubic) output.push_back(ch.inTangents[k]);
            output.push_back(ch.values[k]);
            if (cubic) output.push_back(ch.outTangents[k]);
        }
        const size_t sampler = anim["samplers"].size();
        anim["samplers"].push_back({{"input", appendFloats(d, ch.times, true)},
                                    {"output", appendFloats(d, output, false)},
                                    {"interpolation", samplerMode(clip.interpolation)}});
        for (int node : nodes)
            anim["channels"].push_back(
                {{"sampler", sampler},
                 {"target", {{"path", "pointer"},
                             {"extensions", {{"KHR_animation_pointer", {{"pointer", weightPointer(size_t(node), ch.target)}}}}}}}});
    }
    json extras{{"fps", clip.fps}};
    if (!clip.curve.empty()) extras["curve"] = clip.curve;
    anim["extras"] = extras;
    if (!d.doc.contains("animations")) d.doc["animations"] = json::array();
    d.doc["animations"].push_back(anim);
    json& used = d.doc["extensionsUsed"];
    if (!used.is_array()) used = json::array();
    if (std::find(used.begin(), used.end(), "KHR_animation_pointer") == used.end()) used.push_back("KHR_animation_pointer");
    return Unit{};
}

}  // namespace

Result<std::vector<std::string>> targetNamesOf(const std::string& path, const MeshSelector& select, Diagnostics& diag,
                                               const Limits& limits) {
    auto model = loadModel(path, diag, limits);
    if (!model) return model.error();
    auto mesh = selectMesh(model.value(), select, path);
    if (!mesh) return mesh.error();
    return meshTargetNames(model.value(), mesh.value(), &diag, path);
}

namespace {

Result<AnimateReport> animateChecked(const std::string& path, const std::string& outputPath, const MeshSelector& select,
                                     const std::vector<Clip>& clips, ClipMerge merge, Diagnostics& diag,
                                     const Limits& limits) {
    auto opened = openEditDoc(path, diag, limits);
    if (!opened) return opened.error();
    EditDoc& d = opened.value();
    auto mesh = selectMesh(d.model, select, path);
    if (!mesh) return mesh.error();
    const size_t n = d.model.meshes[size_t(mesh.value())].primitives[0].targets.size();
    const std::vector<int> nodes = nodesOfMesh(d.model, mesh.value());
    if (nodes.empty())
        return Error{ErrorKind::Input, path, 0, "no node instances mesh " + meshLabel(d.model, mesh.value()),
                     "a weights animation drives a node: add a node with \"mesh\": " + std::to_string(mesh.value())};
    if (auto existing = readWeightClips(d.model, mesh.value(), path); !existing) return existing.error();

    AnimateReport report;
    report.mesh = meshLabel(d.model, mesh.value());
    if (merge == ClipMerge::Replace)
        report.removed = removeWeightChannels(d.doc, std::set<int>(nodes.begin(), nodes.end()), report.channelsRemoved);
    std::set<std::string> names;
    if (d.doc.contains("animations"))
        for (const json& a : d.doc["animations"]) names.insert(a.value("name", ""));
    for (const Clip& clip : clips) {
        if (names.count(clip.name))
            return Error{ErrorKind::Usage, path, 0, "the file already has an animation named '" + clip.name + "'",
                         merge == ClipMerge::Keep ? "rename the clip, or pass {replaceClips} to drop the mesh's weight clips first"
                                                  : "it animates more than this mesh's weights: rename the clip"};
        names.insert(clip.name);
        if (!clip.channels.empty()) {
            if (auto ok = addPointerAnimation(d, clip, n, nodes); !ok) return ok.error();
            report.added.push_back(clip.name);
            continue;
        }
        const size_t keys = clip.times.size();
        const bool cubic = clip.interpolation == Interpolation::CubicSpline;
        if (keys == 0 || clip.values.size() != keys * n ||
            (cubic && (clip.inTangents.size() != keys * n || clip.outTangents.size() != keys * n)))
            return Error{ErrorKind::Usage, "", 0, "clip '" + clip.name + "' does not hold one weight per target per key",
                         "the mesh has " + std::to_string(n) + " targets"};
        std::vector<float> output;
        output.reserve(keys * n * (cubic ? 3 : 1));
        for (size_t k = 0; k < keys; ++k) {
            if (cubic) output.insert(output.end(), clip.inTangents.begin() + long(k * n), clip.inTangents.begin() + long(k * n + n));
            output.insert(output.end(), clip.values.begin() + long(k * n), clip.values.begin() + long(k * n + n));
            if (cubic) output.insert(output.end(), clip.outTangents.begin() + long(k * n), clip.outTangents.begin() + long(k * n + n));
        }
        json anim{{"name", clip.name},
                  {"samplers", json::array({{{"input", appendFloats(d, clip.times, true)},
                                             {"output", appendFloats(d, output, false)},
                                             {"interpolation", samplerMode(clip.interpolation)}}})},
                  {"channels", json::array()}};
        for (int node : nodes) anim["channels"].push_back({{"sampler", 0}, {"target", {{"node", node}, {"path", "weights"}}}});
        json extras{{"fps", clip.fps}};
        if (!clip.curve.empty()) extras["curve"] = clip.curve;
        anim["extras"] = extras;
        if (!d.doc.contains("animations")) d.doc["animations"] = json::array();
        d.doc["animations"].push_back(anim);
        report.added.push_back(clip.name);
    }
    auto files = encodeEditDoc(d, outputPath);
    if (!files) return files.error();
    report.files = std::move(files.value());
    return report;
}

}  // namespace

Result<AnimateReport> animateGltf(const std::string& path, const std::string& outputPath, const MeshSelector& select,
                                  const std::vector<Clip>& clips, ClipMerge merge, Diagnostics& diag,
                                  const Limits& limits) {
    try {
        return animateChecked(path, outputPath, select, clips, merge, diag, limits);
    } catch (const nlohmann::json::exception& e) {  // a backstop: the members used were checked
        return Error{ErrorKind::Input, path, 0, std::string("unexpected JSON member type: ") + e.what(),
                     "check the file with the Khronos glTF-Validator"};
    }
}

}  // namespace morphkit
