// morphkit._morphkit: the C++ side of the Python module (python/morphkit/__init__.py is the API).
// Each function takes plain Python values (the wrapper has checked their types and shapes) and
// returns (error, value, warnings): error None or a dict {kind, file, line, message, hint}, so that
// the wrapper raises the right morphkit.Error subclass and passes warnings to Python's `warnings`.
#include "morphkit/build.hpp"
#include "morphkit/rig.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace morphkit;

namespace {

const char* kindName(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage: return "usage";
        case ErrorKind::Input: return "input";
        case ErrorKind::Output: return "output";
    }
    return "input";
}

py::dict errorDict(const Error& e) {
    py::dict d;
    d["kind"] = kindName(e.kind);
    d["file"] = e.file;
    d["line"] = e.line;
    d["message"] = e.message;
    d["hint"] = e.advice;
    return d;
}

py::list warningList(const Diagnostics& diag) {
    py::list out;
    for (const auto& w : diag.warnings) out.append(py::make_tuple(w.file, w.line, w.message));
    return out;
}

template <class T>
py::tuple outcome(const Result<T>& r, py::object value, const Diagnostics& diag) {
    if (!r) return py::make_tuple(errorDict(r.error()), py::none(), warningList(diag));
    return py::make_tuple(py::none(), std::move(value), warningList(diag));
}

template <class T>
T get(const py::dict& d, const char* key, T fallback) {
    if (!d.contains(key) || d[key].is_none()) return fallback;
    return d[key].cast<T>();
}

// A 1-D numpy array (the wrapper made it contiguous and of the right dtype) as a vector.
template <class T>
std::vector<T> vec(const py::dict& d, const char* key) {
    if (!d.contains(key) || d[key].is_none()) return {};
    auto a = d[key].cast<py::array_t<T, py::array::c_style | py::array::forcecast>>();
    return std::vector<T>(a.data(), a.data() + a.size());
}

void readOptions(const py::dict& o, BuildOptions& b, ClipInputs& clips) {
    b.scale = get<float>(o, "scale", b.scale);
    b.normals = get<std::string>(o, "normals", "auto") == "none" ? NormalsMode::None : NormalsMode::Auto;
    const std::string sparse = get<std::string>(o, "sparse", "auto");
    b.sparse = sparse == "always" ? SparseMode::Always : sparse == "never" ? SparseMode::Never : SparseMode::Auto;
    b.deltaEpsilon = get<float>(o, "delta_epsilon", b.deltaEpsilon);
    b.threads = get<unsigned>(o, "threads", b.threads);
    b.quantize = get<bool>(o, "quantize", b.quantize);
    b.positionBits = get<int>(o, "position_bits", b.positionBits);
    b.positionError = get<double>(o, "position_error", b.positionError);
    b.morphRounding = get<std::string>(o, "morph_rounding", "delta") == "position" ? MorphRounding::Position
                                                                                    : MorphRounding::Delta;
    b.clampNormalDeltas = get<std::string>(o, "normal_deltas", "clamp") == "clamp";
    const std::string compress = get<std::string>(o, "compress", "none");
    b.compress = compress == "meshopt" ? Compression::Meshopt : compress == "draco" ? Compression::Draco
                                                                                    : Compression::None;
    b.dropUnusedTexcoords = get<bool>(o, "drop_unused_texcoords", b.dropUnusedTexcoords);
    b.mergeMaterials = get<bool>(o, "merge_materials", b.mergeMaterials);
    Limits& l = b.limits;
    l.maxInputBytes = get<uint64_t>(o, "max_input_bytes", l.maxInputBytes);
    l.maxSideFileBytes = get<uint64_t>(o, "max_side_file_bytes", l.maxSideFileBytes);
    l.maxJsonDepth = get<int>(o, "max_json_depth", l.maxJsonDepth);
    l.maxCoordinate = get<double>(o, "max_coordinate", l.maxCoordinate);
    l.maxFrames = get<uint64_t>(o, "max_frames", l.maxFrames);
    l.maxKeys = get<uint64_t>(o, "max_keys", l.maxKeys);
    l.maxCaptureColumns = get<uint64_t>(o, "max_capture_columns", l.maxCaptureColumns);
    l.allowOutsidePaths = get<bool>(o, "allow_outside_paths", l.allowOutsidePaths);

    clips.timelineFile = get<std::string>(o, "timeline", "");
    AnimationOptions& a = clips.animation;
    a.frames = get<int>(o, "frames", a.frames);
    a.interpolation = curveFromName(get<std::string>(o, "interpolation", "linear")).value_or(Curve::Linear);
    a.fps = get<double>(o, "fps", a.fps);
    a.bakeFps = get<double>(o, "bake", a.bakeFps);
    clips.captures = get<std::vector<std::string>>(o, "captures", {});
    CaptureOptions& c = clips.capture;
    c.mapPath = get<std::string>(o, "capture_map", "");
    c.format = captureFormatFromName(get<std::string>(o, "capture_format", "auto")).value_or(CaptureFormat::Auto);
    c.fit = fitModeFromName(get<std::string>(o, "fit", "hermite")).value_or(FitMode::Hermite);
    c.tolerance = get<double>(o, "fit_tolerance", c.tolerance);
    c.timecodeFps = get<double>(o, "timecode_fps", c.timecodeFps);
    c.strict = get<bool>(o, "strict", c.strict);
    if (o.contains("fps") && !o["fps"].is_none()) c.fps = a.fps;  // a generic CSV's frame column, as the CLI
    if (o.contains("trim") && !o["trim"].is_none()) {
        auto t = o["trim"].cast<std::pair<double, double>>();
        c.trim = true, c.trimStart = t.first, c.trimEnd = t.second;
    }
    clips.clipName = get<std::string>(o, "clip_name", "");
}

// A timeline given as a dict (the wrapper passes it as JSON text): parsed and checked as a file's
// would be, against the targets' names; "<timeline>" names it in errors.
std::optional<Error> readTimelineText(const py::dict& o, const std::vector<std::string>& names, ClipInputs& clips,
                                      const Limits& limits) {
    if (!o.contains("timeline_text") || o["timeline_text"].is_none()) return std::nullopt;
    auto t = parseTimeline(o["timeline_text"].cast<std::string>(), "<timeline>", names, limits);
    if (!t) return t.error();
    clips.timeline = std::move(t.value());
    return std::nullopt;
}

py::dict reportDict(const BuildReport& r) {
    py::dict d;
    d["files"] = r.files;
    d["glb"] = r.files.empty() ? py::object(py::bytes(reinterpret_cast<const char*>(r.glb.data()), r.glb.size()))
                               : py::object(py::none());
    d["vertices"] = r.vertices;
    d["triangles"] = r.triangles;
    d["primitives"] = r.primitives;
    d["targets"] = r.targets;
    d["clips"] = r.clips;
    d["input_bytes"] = r.inputBytes;
    d["output_bytes"] = r.outputBytes;
    d["bytes_by_category"] = r.bytesByCategory;
    if (r.quantization) {
        py::dict q;
        q["step"] = r.quantization->step;
        q["max_base_error"] = r.quantization->maxBaseError;
        q["max_morphed_error"] = r.quantization->maxMorphedError;
        d["quantization"] = q;
    } else {
        d["quantization"] = py::none();
    }
    py::list captures;
    for (const auto& c : r.captures) {
        py::dict cd;
        cd["file"] = c.file;
        cd["clip"] = c.clip;
        cd["format"] = captureFormatName(c.format);
        cd["channels"] = c.channels;
        cd["targets"] = c.targets;
        cd["rows"] = c.fit.rows;
        cd["keys"] = c.fit.keys;
        cd["max_error"] = c.fit.maxError;
        cd["worst_target"] = c.worstTarget;
        cd["worst_time"] = c.fit.worstTime;
        captures.append(cd);
    }
    d["captures"] = captures;
    py::list rig;  // what each rig operation made (docs/rig.md); empty without a rig
    for (const auto& op : r.rig)
        rig.append(py::dict(py::arg("op") = op.op, py::arg("source") = op.source, py::arg("targets") = op.targets,
                            py::arg("keys") = op.keys, py::arg("max_error") = op.maxError,
                            py::arg("fitted") = op.fitted, py::arg("unmatched") = op.unmatched));
    d["rig"] = rig;
    py::list warnings;
    for (const auto& w : r.warnings) warnings.append(py::make_tuple(w.file, w.line, w.message));
    d["warnings"] = warnings;
    d["seconds"] = py::dict(py::arg("read") = r.readSeconds, py::arg("encode") = r.encodeSeconds,
                            py::arg("write") = r.writeSeconds);
    return d;
}

// The rest of a build, from files or arrays: the options both take, the timeline, the call.
template <typename Options, typename Build>
py::tuple runBuild(Options& o, const std::string& output, const std::string& name, const py::dict& options,
                   Build build) {
    o.output = output;
    o.name = name;
    o.fsync = get<bool>(options, "fsync", false);
    readOptions(options, o.build, o.clips);
    Diagnostics diag;
    std::vector<std::string> names;
    for (const auto& t : o.targets) names.push_back(t.name);
    if (auto e = readTimelineText(options, names, o.clips, o.build.limits))
        return outcome(Result<Unit>(*e), py::none(), diag);
    Result<BuildReport> r = Error{};
    {
        py::gil_scoped_release release;  // the build runs on worker threads and takes no Python objects
        r = build(o, diag);
    }
    return outcome(r, r ? py::object(reportDict(r.value())) : py::object(py::none()), diag);
}

py::tuple buildFiles(const std::string& neutral, const std::vector<std::pair<std::string, std::string>>& targets,
                     const std::string& output, const std::string& name, const py::dict& options) {
    BuildFileOptions o;
    o.neutral = neutral;
    for (const auto& [n, p] : targets) o.targets.push_back({n, p});
    return runBuild(o, output, name, options,
                    [](const BuildFileOptions& x, Diagnostics& d) { return buildFile(x, d); });
}

py::tuple buildArrays(const py::dict& neutral, const py::list& targets, const std::string& output,
                      const std::string& name, const py::dict& options) {
    BuildArraysOptions o;
    MeshArrays& m = o.neutral;
    m.positions = vec<float>(neutral, "positions");
    m.normals = vec<float>(neutral, "normals");
    m.texcoords = vec<float>(neutral, "texcoords");
    m.faceSizes = vec<uint32_t>(neutral, "face_sizes");
    m.indices = vec<uint32_t>(neutral, "indices");
    m.normalIndices = vec<uint32_t>(neutral, "normal_indices");
    m.texcoordIndices = vec<uint32_t>(neutral, "texcoord_indices");
    m.faceMaterials = vec<int32_t>(neutral, "face_materials");
    if (neutral.contains("materials"))
        for (const auto& item : neutral["materials"].cast<py::list>()) {
            const auto md = item.cast<py::dict>();
            MaterialArrays mat;
            mat.name = get<std::string>(md, "name", "");
            const auto c = get<std::vector<float>>(md, "color", {1.0f, 1.0f, 1.0f, 1.0f});
            for (size_t k = 0; k < 4 && k < c.size(); ++k) mat.baseColor[int(k)] = c[k];
            mat.texture = get<std::string>(md, "texture", "");
            m.materials.push_back(mat);
        }
    for (const auto& item : targets) {
        const auto td = item.cast<py::dict>();
        TargetArrays t;
        t.name = td["name"].cast<std::string>();
        t.positions = vec<float>(td, "positions");
        t.indices = vec<uint32_t>(td, "indices");
        t.deltas = vec<float>(td, "deltas");
        t.normals = vec<float>(td, "normals");
        o.targets.push_back(std::move(t));
    }
    return runBuild(o, output, name, options,
                    [](const BuildArraysOptions& x, Diagnostics& d) { return buildFromArrays(x, d); });
}

// The keys of `morphkit inspect --json` (tools/cli/cmd_inspect.cpp).
py::dict inspectDict(const InspectReport& r) {
    py::dict j;
    j["file"] = r.file;
    j["fileBytes"] = r.fileBytes;
    j["generator"] = r.generator;
    j["extensionsUsed"] = r.extensionsUsed;
    j["extensionsRequired"] = r.extensionsRequired;
    j["bytes"] = r.bytesByCategory;
    if (r.quantization)
        j["quantization"] = py::dict(py::arg("step") = r.quantization->step,
                                     py::arg("maxBaseError") = r.quantization->maxBaseError,
                                     py::arg("maxMorphedError") = r.quantization->maxMorphedError);
    py::list meshes;
    for (const auto& m : r.meshes) {
        py::list prims, targets;
        for (const auto& p : m.primitives)
            prims.append(py::dict(py::arg("vertices") = p.vertices, py::arg("triangles") = p.triangles,
                                  py::arg("mode") = p.mode, py::arg("material") = p.material,
                                  py::arg("attributes") = p.attributes, py::arg("compression") = p.compression));
        for (const auto& t : m.targets)
            targets.append(py::dict(py::arg("name") = t.name, py::arg("maxDisplacement") = t.maxDisplacement,
                                    py::arg("sparse") = t.sparse));
        meshes.append(py::dict(py::arg("name") = m.name, py::arg("primitives") = prims, py::arg("targets") = targets));
    }
    j["meshes"] = meshes;
    py::list animations;
    for (const auto& a : r.animations)
        animations.append(py::dict(py::arg("name") = a.name, py::arg("duration") = a.duration, py::arg("keys") = a.keys,
                                   py::arg("interpolations") = a.interpolations, py::arg("curve") = a.curve,
                                   py::arg("fps") = a.fps, py::arg("channels") = a.channels,
                                   py::arg("minWeight") = a.minWeight, py::arg("maxWeight") = a.maxWeight,
                                   py::arg("cubicTangents") = a.cubicTangents));
    j["animations"] = animations;
    return j;
}

Limits limitsOf(const py::dict& o) {
    BuildOptions b;
    ClipInputs unused;
    readOptions(o, b, unused);
    return b.limits;
}

// A rig file (docs/rig.md) holds the whole build; what it cannot hold comes from `options`, as
// `morphkit build --rig` takes it: threads, fsync and the limits (the wrapper allows no others).
py::tuple buildRig(const std::string& rigPath, const std::string& output, const std::string& name,
                   const py::dict& options) {
    const Limits limits = limitsOf(options);
    Diagnostics diag;
    auto rig = loadRigFile(rigPath, limits);
    if (!rig) return outcome(Result<Unit>(rig.error()), py::none(), diag);
    BuildFileOptions o = std::move(rig.value());
    o.output = output;
    if (!name.empty()) o.name = name;  // else the rig file's, else the output's stem
    o.build.limits = limits;
    if (options.contains("threads") && !options["threads"].is_none()) o.build.threads = options["threads"].cast<unsigned>();
    o.fsync = get<bool>(options, "fsync", false);
    Result<BuildReport> r = Error{};
    {
        py::gil_scoped_release release;
        r = buildFile(o, diag);
    }
    return outcome(r, r ? py::object(reportDict(r.value())) : py::object(py::none()), diag);
}

py::tuple inspect(const std::string& path, const py::dict& options) {
    Diagnostics diag;
    auto r = inspectFile(path, diag, limitsOf(options));
    return outcome(r, r ? py::object(inspectDict(r.value())) : py::object(py::none()), diag);
}

// Every clip: (name, fps, times, columns, weights (frames, columns)).
py::tuple sample(const std::string& path, const std::string& clip, double fps, const py::dict& options) {
    Diagnostics diag;
    SampleOptions so;
    so.clip = clip;
    so.fps = fps;
    auto r = sampleFile(path, so, diag, limitsOf(options));
    py::list clips;
    if (r)
        for (const auto& c : r.value().clips) {
            py::array_t<double> times(py::ssize_t(c.times.size()));
            std::copy(c.times.begin(), c.times.end(), times.mutable_data());
            py::array_t<double> weights({py::ssize_t(c.rows.size()), py::ssize_t(c.columns.size())});
            double* w = weights.mutable_data();
            for (const auto& row : c.rows) w = std::copy(row.begin(), row.end(), w);
            clips.append(py::make_tuple(c.name, c.fps, times, c.columns, weights));
        }
    return outcome(r, clips, diag);
}

}  // namespace

PYBIND11_MODULE(_morphkit, m) {
    m.doc() = "morphkit's C++ core; use the `morphkit` package, not this module.";
    m.attr("version") = kVersion;
    m.def("build_files", &buildFiles);
    m.def("build_arrays", &buildArrays);
    m.def("build_rig", &buildRig);
    m.def("inspect", &inspect);
    m.def("sample", &sample);
}
