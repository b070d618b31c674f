// `sample`: evaluates the morph-weight animations of any glTF 2.0 file frame by frame, written from
// the specification (Animations; Appendix C) and reading only the file: no timeline or Clip code,
// so a round trip through it checks the exporter rather than repeating it.
#include "gltf/gltf_model.hpp"
#include "gltf/pointer_read.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace morphkit {
namespace {

// One target's KHR_animation_pointer channel (/nodes/{n}/weights/{k}): a SCALAR sampler.
struct ElementTrack {
    size_t target = 0;
    std::vector<float> input, output;
    SamplerMode mode = SamplerMode::Linear;
};

// One `weights` channel, its sampler's data read out of the file; or a node's pointer channels.
struct WeightTrack {
    std::vector<float> input;   // key times, seconds
    std::vector<float> output;  // as stored: n per key (x3 for CUBICSPLINE)
    SamplerMode mode = SamplerMode::Linear;
    size_t n = 0;               // weights per key = the mesh's target count
    std::vector<std::string> names;
    // Pointer channels (docs/pointer.md): the targets they drive; the others hold the object
    // model's default, node.weights, else mesh.weights, else 0.
    bool pointer = false;
    std::vector<ElementTrack> elements;
    std::vector<double> defaults;
};

std::optional<SamplerMode> modeOf(const std::string& interpolation) {
    if (interpolation == "STEP") return SamplerMode::Step;
    if (interpolation == "LINEAR" || interpolation.empty()) return SamplerMode::Linear;  // the spec's default
    if (interpolation == "CUBICSPLINE") return SamplerMode::CubicSpline;
    return std::nullopt;
}

Error fileError(const std::string& path, const std::string& what) {
    return Error{ErrorKind::Input, path, 0, what, "check the file with the Khronos glTF-Validator"};
}

// A sampler's mode, key times (checked: SCALAR, finite, strictly increasing, as the evaluator's
// binary search needs) and output values, as stored. Counts are checked by the caller.
struct SamplerData {
    SamplerMode mode = SamplerMode::Linear;
    std::vector<float> input, output;
};

Result<SamplerData> readSampler(const tinygltf::Model& model, const tinygltf::AnimationSampler& sampler,
                                const std::string& where, const std::string& path) {
    SamplerData d;
    const auto mode = modeOf(sampler.interpolation);
    if (!mode) return fileError(path, where + "unknown interpolation '" + sampler.interpolation + "'");
    d.mode = *mode;
    int components = 0;
    auto input = readAccessor(model, sampler.input, components);
    if (!input) return Error{input.error().kind, path, 0, where + input.error().message, input.error().advice};
    const std::string inputAt = "/accessors/" + std::to_string(sampler.input);
    if (components != 1) return fileError(path, where + inputAt + ": sampler input must be SCALAR key times");
    for (size_t k = 0; k < input.value().size(); ++k)
        if (!std::isfinite(input.value()[k]) || (k > 0 && !(input.value()[k] > input.value()[k - 1])))
            return fileError(path, where + inputAt + ": key time " + std::to_string(k) +
                                       " is not finite or not greater than the one before (times must strictly increase)");
    auto output = readAccessor(model, sampler.output, components);
    if (!output) return Error{output.error().kind, path, 0, where + output.error().message, output.error().advice};
    d.input = std::move(input.value());
    d.output = std::move(output.value());
    return d;
}

Result<WeightTrack> readTrack(const tinygltf::Model& model, const tinygltf::Animation& anim,
                              const tinygltf::AnimationChannel& ch, const std::string& path) {
    const std::string where = "animation '" + anim.name + "': ";
    if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size()) return fileError(path, where + "channel has no sampler");
    if (ch.target_node < 0 || size_t(ch.target_node) >= model.nodes.size()) return fileError(path, where + "channel has no node");
    const auto& node = model.nodes[size_t(ch.target_node)];
    if (node.mesh < 0 || size_t(node.mesh) >= model.meshes.size() || model.meshes[size_t(node.mesh)].primitives.empty())
        return fileError(path, where + "weights channel targets a node without a mesh");
    const auto& mesh = model.meshes[size_t(node.mesh)];
    const auto& sampler = anim.samplers[size_t(ch.sampler)];
    WeightTrack track;
    auto data = readSampler(model, sampler, where, path);
    if (!data) return data.error();
    track.mode = data.value().mode;
    track.n = mesh.primitives[0].targets.size();  // the count the validator checks against, too
    track.names = targetNamesOf(mesh, track.n);
    track.input = std::move(data.value().input);
    track.output = std::move(data.value().output);
    const size_t per = track.mode == SamplerMode::CubicSpline ? 3 : 1;
    if (track.input.empty() || track.output.size() != track.input.size() * track.n * per)
        return fileError(path, where + "sampler output holds " + std::to_string(track.output.size()) +
                                   " values, expected " + std::to_string(per) + " x keys x targets");
    return track;
}

// The sampler of a pointer channel, key times checked as readTrack checks them; gltf_check made
// sure of the pointer, the node, the target and a SCALAR float output.
Result<ElementTrack> readElement(const tinygltf::Model& model, const tinygltf::Animation& anim,
                                 const tinygltf::AnimationChannel& ch, size_t target, const std::string& pointer,
                                 const std::string& path) {
    const std::string where = "animation '" + anim.name + "': ";
    if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size()) return fileError(path, where + "channel has no sampler");
    const auto& sampler = anim.samplers[size_t(ch.sampler)];
    ElementTrack e;
    e.target = target;
    auto data = readSampler(model, sampler, where, path);
    if (!data) return data.error();
    e.mode = data.value().mode;
    e.input = std::move(data.value().input);
    e.output = std::move(data.value().output);
    const size_t per = e.mode == SamplerMode::CubicSpline ? 3 : 1;
    if (e.input.empty() || e.output.size() != e.input.size() * per)
        return fileError(path, where + "the sampler of pointer \"" + pointer + "\" holds " +
                                   std::to_string(e.output.size()) + " values, expected " + std::to_string(per) +
                                   " x keys");
    return e;
}

// A node's pointer channels as one track of every target of its mesh.
WeightTrack pointerTrack(const tinygltf::Model& model, size_t node) {
    WeightTrack t;
    t.pointer = true;
    const auto& n = model.nodes[node];
    const auto& mesh = model.meshes[size_t(n.mesh)];
    t.n = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    t.names = targetNamesOf(mesh, t.n);
    t.defaults.assign(t.n, 0.0);
    const std::vector<double>& given = n.weights.size() == t.n ? n.weights : mesh.weights;
    if (given.size() == t.n) t.defaults = given;
    return t;
}

// The last key time of any track: from the data, not the accessors' `max` (which may be missing,
// or lie: a smaller one cut the output to one frame).
double durationOf(const std::vector<WeightTrack>& tracks) {
    double duration = 0;
    for (const auto& t : tracks) {
        if (!t.input.empty()) duration = std::max(duration, double(t.input.back()));
        for (const auto& e : t.elements)
            if (!e.input.empty()) duration = std::max(duration, double(e.input.back()));
    }
    return duration;
}

double fpsOf(const tinygltf::Animation& anim, double requested) {
    if (requested > 0) return requested;
    if (anim.extras.Has("fps") && anim.extras.Get("fps").IsNumber() && anim.extras.Get("fps").GetNumberAsDouble() > 0)
        return anim.extras.Get("fps").GetNumberAsDouble();
    return 24.0;
}

// Frames k = 0..round(duration * fps), counted in double before any is evaluated: --fps 1e9 or a
// clip lasting 10^12 s is refused, not looped over.
Result<Unit> checkFrameCount(const SampledClip& clip, bool fpsGiven, const Limits& limits, const std::string& path) {
    const double frames = std::floor(clip.duration * clip.fps + 0.5) + 1;
    if (frames <= double(limits.maxFrames)) return Unit{};  // false for NaN too
    char what[200];
    std::snprintf(what, sizeof what, " (%.4g s at %.4g fps) would take %.4g frames, more than the limit of %llu",
                  clip.duration, clip.fps, frames, static_cast<unsigned long long>(limits.maxFrames));
    // An --fps the user chose is a usage problem; the file's own duration and fps are the input's.
    return Error{fpsGiven ? ErrorKind::Usage : ErrorKind::Input, path, 0, "animation '" + clip.name + "'" + what,
                 "sample at a lower {fps}, pick one clip with {clip}, or raise {maxFrames} (docs/limits.md)"};
}

// The numbers sampling keeps (frames x weights, every clip of the file) and the sampler values it
// read to make them, against one budget: memory then stays within about 8 bytes per number whatever
// the file asks for (docs/limits.md). `used` carries the count from clip to clip.
Result<Unit> checkValues(const std::string& clipName, double more, const char* what, uint64_t& used,
                         const Limits& limits, const std::string& path, bool fpsGiven) {
    if (more <= double(limits.maxSampleValues - std::min(used, limits.maxSampleValues))) {
        used += uint64_t(more);
        return Unit{};
    }
    char text[200];
    std::snprintf(text, sizeof text, "%s %.4g numbers, more than the limit of %llu%s", what, more,
                  static_cast<unsigned long long>(limits.maxSampleValues),
                  used ? (" with the " + std::to_string(used) + " read and made before it").c_str() : "");
    return Error{fpsGiven ? ErrorKind::Usage : ErrorKind::Input, path, 0, "animation '" + clipName + "': " + text,
                 "pick one clip with {clip}, sample at a lower {fps}, or raise {maxSampleValues} if the file is genuine "
                 "(docs/limits.md)"};
}

Result<std::optional<SampledClip>> sampleAnimation(const tinygltf::Model& model, const tinygltf::Animation& anim,
                                                   const SampleOptions& options, const std::string& path,
                                                   const Limits& limits, uint64_t& used) {
    // Every sampler read (a weights track or one pointer element): its keys, and its numbers
    // against the file's budget.
    auto admit = [&](const std::vector<float>& input, const std::vector<float>& output) -> Result<Unit> {
        if (input.size() > limits.maxKeys)
            return Error{ErrorKind::Input, path, 0,
                         "animation '" + anim.name + "': a sampler has " + std::to_string(input.size()) +
                             " keys, more than the limit of " + std::to_string(limits.maxKeys),
                         "raise the limit with {maxKeys} if the file is genuine (docs/limits.md)"};
        return checkValues(anim.name, double(input.size() + output.size()), "its samplers hold", used, limits, path,
                           false);
    };
    std::vector<WeightTrack> tracks;
    std::vector<std::string> nodeNames;
    for (const auto& channel : anim.channels) {
        tinygltf::AnimationChannel ch = channel;
        if (ch.target_path == "pointer" && ch.target_extensions.count("KHR_animation_pointer")) {
            // A pointer to a node's whole weights array is a weights channel.
            const auto& ext = ch.target_extensions.at("KHR_animation_pointer");
            const auto wp = ext.Has("pointer") && ext.Get("pointer").IsString()
                                ? parseWeightPointer(ext.Get("pointer").Get<std::string>())
                                : std::nullopt;
            if (wp && !wp->target) ch.target_node = int(wp->node), ch.target_path = "weights";
        }
        if (ch.target_path != "weights") continue;
        auto track = readTrack(model, anim, ch, path);
        if (!track) return track.error();
        if (auto ok = admit(track.value().input, track.value().output); !ok) return ok.error();
        tracks.push_back(std::move(track.value()));
        const auto& node = model.nodes[size_t(ch.target_node)];
        nodeNames.push_back(node.name.empty() ? "node" + std::to_string(ch.target_node) : node.name);
    }
    // KHR_animation_pointer channels on weights, one track per node in the order first seen.
    std::map<size_t, size_t> trackOfNode;
    for (const auto& ch : anim.channels) {
        if (ch.target_path != "pointer" || !ch.target_extensions.count("KHR_animation_pointer")) continue;
        const auto& ext = ch.target_extensions.at("KHR_animation_pointer");
        if (!ext.Has("pointer") || !ext.Get("pointer").IsString()) continue;
        const auto wp = parseWeightPointer(ext.Get("pointer").Get<std::string>());
        if (!wp || !wp->target) continue;  // other properties; a whole-array pointer is below
        auto it = trackOfNode.find(wp->node);
        if (it == trackOfNode.end()) {
            it = trackOfNode.emplace(wp->node, tracks.size()).first;
            tracks.push_back(pointerTrack(model, wp->node));
            const auto& node = model.nodes[wp->node];
            nodeNames.push_back(node.name.empty() ? "node" + std::to_string(wp->node) : node.name);
        }
        auto e = readElement(model, anim, ch, *wp->target, ext.Get("pointer").Get<std::string>(), path);
        if (!e) return e.error();
        if (auto ok = admit(e.value().input, e.value().output); !ok) return ok.error();
        tracks[it->second].elements.push_back(std::move(e.value()));
    }
    if (tracks.empty()) return std::optional<SampledClip>{};
    SampledClip clip;
    clip.name = anim.name;
    clip.fps = fpsOf(anim, options.fps);
    clip.duration = durationOf(tracks);
    for (size_t c = 0; c < tracks.size(); ++c)
        for (const auto& name : tracks[c].names) clip.columns.push_back(tracks.size() == 1 ? name : nodeNames[c] + "." + name);
    if (auto ok = checkFrameCount(clip, options.fps > 0, limits, path); !ok) return ok.error();
    const long last = std::lround(clip.duration * clip.fps);
    char frames[120];
    std::snprintf(frames, sizeof frames, "%ld frames x %zu weights would take", last + 1, clip.columns.size());
    if (auto ok = checkValues(anim.name, double(last + 1) * double(clip.columns.size() + 1), frames, used, limits, path,
                              options.fps > 0);
        !ok)
        return ok.error();
    for (long k = 0; k <= last; ++k) {
        const double t = double(k) / clip.fps;
        std::vector<double> row;
        for (const auto& tr : tracks) {
            if (!tr.pointer) {
                for (size_t i = 0; i < tr.n; ++i) row.push_back(evaluateSampler(tr.input, tr.output, tr.mode, tr.n, i, t));
                continue;
            }
            const size_t at = row.size();
            row.insert(row.end(), tr.defaults.begin(), tr.defaults.end());
            for (const auto& e : tr.elements) row[at + e.target] = evaluateSampler(e.input, e.output, e.mode, 1, 0, t);
        }
        clip.times.push_back(t);
        clip.rows.push_back(std::move(row));
    }
    return std::optional<SampledClip>{std::move(clip)};
}

}  // namespace

double evaluateSampler(const std::vector<float>& input, const std::vector<float>& output, SamplerMode mode, size_t n,
                       size_t i, double t) {
    const size_t keys = input.size();
    const bool cubic = mode == SamplerMode::CubicSpline;
    // CUBICSPLINE stores per key: n in-tangents a, n values v, n out-tangents b.
    auto v = [&](size_t k) { return double(output[(cubic ? 3 * k + 1 : k) * n + i]); };
    if (keys == 0) return 0;
    if (t <= input.front()) return v(0);
    if (t >= input.back()) return v(keys - 1);
    const size_t k = size_t(std::upper_bound(input.begin(), input.end(), t,
                                             [](double x, float key) { return x < double(key); }) -
                            input.begin()) - 1;  // t_k <= t < t_k+1
    if (mode == SamplerMode::Step) return v(k);
    const double td = double(input[k + 1]) - double(input[k]);
    const double s = (t - double(input[k])) / td;
    if (mode == SamplerMode::Linear) return v(k) * (1 - s) + v(k + 1) * s;
    const double b = output[(3 * k + 2) * n + i];    // out-tangent of key k, per second
    const double a = output[(3 * k + 3) * n + i];    // in-tangent of key k+1, per second
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v(k) + td * (s3 - 2 * s2 + s) * b + (-2 * s3 + 3 * s2) * v(k + 1) + td * (s3 - s2) * a;
}

Result<SampleReport> sampleFile(const std::string& path, const SampleOptions& options, Diagnostics& diag,
                                const Limits& limits) {
    if (options.fps < 0 || !std::isfinite(options.fps))
        return Error{ErrorKind::Usage, "", 0, "{fps} must be a positive number", ""};
    auto model = loadModel(path, diag, limits);
    if (!model) return model.error();
    SampleReport report;
    report.file = path;
    std::vector<std::string> names;
    uint64_t used = 0;  // numbers read and made so far (Limits::maxSampleValues)
    for (const auto& anim : model.value().animations) {
        names.push_back(anim.name);
        if (!options.clip.empty() && anim.name != options.clip) continue;
        auto clip = sampleAnimation(model.value(), anim, options, path, limits, used);
        if (!clip) return clip.error();
        if (clip.value()) report.clips.push_back(std::move(*clip.value()));
        else diag.warnings.push_back({path, 0, "animation '" + anim.name + "' has no weights channel (nor a pointer to a weight); skipped"});
    }
    if (!options.clip.empty() && std::find(names.begin(), names.end(), options.clip) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        return Error{ErrorKind::Usage, path, 0, "no animation named '" + options.clip + "'",
                     names.empty() ? "the file has no animations" : "animations: " + list};
    }
    // Nothing to print is an answer a script must not mistake for success (exit 3, README "Exit codes").
    if (report.clips.empty())
        return Error{ErrorKind::Input, path, 0,
                     names.empty() ? "the file has no animations: no morph weights to sample"
                                   : "none of the file's " + std::to_string(names.size()) +
                                         " animations drives morph weights: nothing to sample",
                     "add clips with morphkit animate, or build with {frames} N or {timeline} FILE"};
    return report;
}

}  // namespace morphkit
