// morphkit._morphkit: the C++ side of the Python module (python/morphkit/__init__.py is the API).
// Each function takes plain Python values (the wrapper has checked their types and shapes) and
// returns (error, value, warnings): error None or a dict {kind, file, line, message, hint}, so that
// the wrapper raises the right morphkit.Error subclass and passes warnings to Python's `warnings`.
#include "morphkit/batch.hpp"
#include "morphkit/build.hpp"
#include "morphkit/version.hpp"
#include "morphkit/commands.hpp"
#include "morphkit/files.hpp"
#include "morphkit/options.hpp"
#include "morphkit/reports.hpp"
#include "morphkit/rig.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <variant>

namespace py = pybind11;
using namespace morphkit;

namespace {

// Python spells an option by its keyword: position_bits.
std::string pythonSpelling(const OptionSpec& spec) { return optionPythonName(spec); }

py::dict errorDict(const Error& error) {
    const Error e = spelledError(error, pythonSpelling);
    py::dict d;
    d["kind"] = errorKindName(e.kind);
    d["file"] = e.file;
    d["line"] = e.line;
    d["message"] = e.message;
    d["hint"] = e.advice;
    d["option"] = e.option.empty() ? std::string() : spellKey(e.option, pythonSpelling);
    return d;
}

py::list warningList(const Diagnostics& diag) {
    py::list out;
    for (const auto& warning : diag.warnings) {
        const Warning w = spelledWarning(warning, pythonSpelling);
        out.append(py::make_tuple(w.file, w.line, w.message));
    }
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

Error typeError(const OptionSpec& spec, const char* what, const py::handle& value) {
    Error e{ErrorKind::Usage, "", 0,
            std::string("must be ") + what + ", not " + std::string(py::str(py::type::of(value).attr("__name__"))) +
                " " + std::string(py::repr(value)),
            ""};
    e.option = spec.key;
    return e;
}

// A Python int as int64, or beyond int64 as +-infinity, which every range refuses (10**400 has no
// double either: pybind11's cast would raise).
std::variant<int64_t, double> intValue(const py::handle& v) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow == 0) return int64_t(x);
    return overflow > 0 ? HUGE_VAL : -HUGE_VAL;
}

// A keyword argument's value as the option table takes it; a value of the wrong Python type is a
// usage error naming the keyword (never a pybind11 cast error). The wrapper has turned paths into str.
Result<OptionValue> valueOf(const OptionSpec& spec, const py::handle& v) {
    const bool isBool = py::isinstance<py::bool_>(v), isInt = py::isinstance<py::int_>(v) && !isBool;
    switch (spec.type) {
        case OptionType::Flag:
            if (!isBool) return typeError(spec, "True or False", v);
            return OptionValue(v.cast<bool>());
        case OptionType::Integer:
            if (isInt) return std::visit([](auto x) { return OptionValue(x); }, intValue(v));
            if (py::isinstance<py::float_>(v)) return OptionValue(v.cast<double>());  // checked to be whole
            return typeError(spec, "an int", v);
        case OptionType::Number:
            if (isInt) return OptionValue(std::visit([](auto x) { return double(x); }, intValue(v)));
            if (py::isinstance<py::float_>(v)) return OptionValue(v.cast<double>());
            return typeError(spec, "a number", v);
        case OptionType::PathList: {
            if (!py::isinstance<py::list>(v)) return typeError(spec, "a list of paths", v);
            std::vector<std::string> paths;
            for (const auto& p : v.cast<py::list>()) {
                if (!py::isinstance<py::str>(p)) return typeError(spec, "a list of paths", v);
                paths.push_back(p.cast<std::string>());
            }
            return OptionValue(paths);
        }
        case OptionType::Interval: {
            if (!py::isinstance<py::tuple>(v) && !py::isinstance<py::list>(v)) return typeError(spec, "(start, end)", v);
            std::vector<double> t;
            for (const auto& x : v.cast<py::sequence>()) {
                if (py::isinstance<py::bool_>(x) || !(py::isinstance<py::int_>(x) || py::isinstance<py::float_>(x)))
                    return typeError(spec, "(start, end) in seconds", v);
                t.push_back(py::isinstance<py::int_>(x) ? std::visit([](auto y) { return double(y); }, intValue(x))
                                                         : x.cast<double>());
            }
            return OptionValue(t);
        }
        default:
            if (!py::isinstance<py::str>(v)) return typeError(spec, "a str", v);
            return OptionValue(v.cast<std::string>());
    }
}

// The keyword arguments of build() (python names) as table values, in the order given; None means
// "not given". Unknown keywords were refused by the wrapper (with "did you mean").
Result<std::vector<std::pair<std::string, OptionValue>>> tableValues(const py::dict& o) {
    std::vector<std::pair<std::string, OptionValue>> out;
    for (const auto& spec : buildOptionTable()) {
        const std::string name = optionPythonName(spec);
        if (!(spec.scopes & kPython) || !o.contains(name) || o[name.c_str()].is_none()) continue;
        auto v = valueOf(spec, o[name.c_str()]);
        if (!v) return v.error();
        out.emplace_back(spec.key, v.value());
    }
    return out;
}

// The table's values into a request, then the rules between them (warnings into `diag`).
Result<BuildRequest> requestOf(const py::dict& o, Diagnostics& diag) {
    auto values = tableValues(o);
    if (!values) return values.error();
    BuildRequest request;
    for (const auto& [key, value] : values.value())
        if (auto ok = setBuildOption(request, key, value); !ok) return ok.error();
    if (auto ok = finishBuildRequest(request, diag); !ok) return ok.error();
    return request;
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

// The build report as `morphkit build --report` writes it (one writer: buildReportJson), and the
// .glb's bytes when nothing was written; the wrapper parses the JSON.
py::tuple reportOf(const BuildFileOptions& request, const BuildReport& r) {
    BuildReportInput in;
    in.output = request.output;
    in.request = &request;
    in.report = &r;
    for (const auto& w : r.warnings) in.warnings.push_back(spelledWarning(w, pythonSpelling));
    in.totalSeconds = r.readSeconds + r.encodeSeconds + r.writeSeconds;
    py::object glb = r.files.empty() ? py::object(py::bytes(reinterpret_cast<const char*>(r.glb.data()), r.glb.size()))
                                     : py::object(py::none());
    return py::make_tuple(buildReportJson(in), glb);
}

// The rest of a build, from files or arrays: the options both take, the timeline, the call.
template <typename Options, typename Build>
py::tuple runBuild(Options& o, const std::string& output, const std::string& name, const py::dict& options,
                   Build build) {
    Diagnostics diag;
    auto request = requestOf(options, diag);
    if (!request) return outcome(Result<Unit>(request.error()), py::none(), diag);
    request.value().build.output = output;
    o.output = output;
    o.name = name;
    o.fsync = request.value().build.fsync;
    o.build = request.value().build.build;
    o.clips = request.value().build.clips;
    std::vector<std::string> names;
    for (const auto& t : o.targets) names.push_back(t.name);
    if (auto e = readTimelineText(options, names, o.clips, o.build.limits))
        return outcome(Result<Unit>(*e), py::none(), diag);
    Result<BuildReport> r = Error{};
    {
        py::gil_scoped_release release;  // the build runs on worker threads and takes no Python objects
        r = build(o, diag);
    }
    return outcome(r, r ? py::object(reportOf(request.value().build, r.value())) : py::object(py::none()), diag);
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

// The limit keywords of inspect and sample (the wrapper allows only those): the table's limit rows.
Result<Limits> limitsOf(const py::dict& o) {
    auto values = tableValues(o);
    if (!values) return values.error();
    BuildRequest request;
    for (const auto& [key, value] : values.value())
        if (auto ok = setBuildOption(request, key, value); !ok) return ok.error();
    return request.build.build.limits;
}

// A rig file (docs/rig.md) holds the whole build; what it cannot hold comes from `options`, as
// `morphkit build --rig` takes it: threads, fsync and the limits (rigBuildRequest refuses others).
py::tuple buildRig(const std::string& rigPath, const std::string& output, const std::string& name,
                   const py::dict& options) {
    Diagnostics diag;
    auto values = tableValues(options);
    if (!values) return outcome(Result<Unit>(values.error()), py::none(), diag);
    auto request = rigBuildRequest(rigPath, values.value());
    if (!request) return outcome(Result<Unit>(request.error()), py::none(), diag);
    BuildFileOptions o = std::move(request.value().build);
    o.output = output;
    if (!name.empty()) o.name = name;  // else the rig file's, else the output's stem
    Result<BuildReport> r = Error{};
    {
        py::gil_scoped_release release;
        r = buildFile(o, diag);
    }
    return outcome(r, r ? py::object(reportOf(o, r.value())) : py::object(py::none()), diag);
}

py::tuple inspect(const std::string& path, const py::dict& options) {
    Diagnostics diag;
    auto limits = limitsOf(options);
    if (!limits) return outcome(Result<Unit>(limits.error()), py::none(), diag);
    auto r = inspectFile(path, diag, limits.value());
    return outcome(r, r ? py::object(py::str(inspectReportJson(r.value()))) : py::object(py::none()), diag);
}

// Every clip: (name, fps, times, columns, weights (frames, columns)).
py::tuple sample(const std::string& path, const std::string& clip, double fps, const py::dict& options) {
    Diagnostics diag;
    SampleOptions so;
    so.clip = clip;
    so.fps = fps;
    auto limits = limitsOf(options);
    if (!limits) return outcome(Result<Unit>(limits.error()), py::none(), diag);
    auto r = sampleFile(path, so, diag, limits.value());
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

// validate(): the library's report as the CLI's --json prints it; exitCode as `morphkit validate`
// gives it (warningsAsErrors: any warning makes it 5).
py::tuple validate(const std::vector<std::string>& files, bool warningsAsErrors, const py::dict& options) {
    Diagnostics diag;
    auto limits = limitsOf(options);
    if (!limits) return outcome(Result<Unit>(limits.error()), py::none(), diag);
    ValidateRequest request;
    request.files = files;
    request.limits = limits.value();
    Result<ValidateReport> r = Error{};
    {
        py::gil_scoped_release release;
        r = runValidate(request, diag);
    }
    if (!r) return outcome(r, py::none(), diag);
    int code = r.value().ok() ? 0 : 3;
    if (code == 0 && warningsAsErrors && (r.value().warnings() > 0 || !diag.warnings.empty())) code = 5;
    return outcome(r, py::str(validateReportJson(r.value(), code)), diag);
}

}  // namespace

py::list filesOf(const std::vector<EncodedFile>& files) {
    py::list out;
    for (const auto& f : files) {
        std::string bytes(f.bytes.begin(), f.bytes.end());
        for (const auto& part : f.tail) bytes.append(part.begin(), part.end());
        out.append(py::make_tuple(f.path, py::bytes(bytes)));
    }
    return out;
}

py::tuple extract(const std::string& input, const std::string& dir, const std::string& mesh, double scale,
                  const py::dict& options) {
    Diagnostics diag;
    auto limits = limitsOf(options);
    if (!limits) return outcome(Result<Unit>(limits.error()), py::none(), diag);
    ExtractRequest request;
    request.input = input, request.outputDir = dir, request.options.select.mesh = mesh;
    request.options.scale = float(scale), request.options.limits = limits.value();
    auto r = runExtract(request, diag);
    if (!r) return outcome(r, py::none(), diag);
    const ExtractReport& e = r.value();
    py::dict d(py::arg("mesh") = e.mesh, py::arg("primitives") = e.primitives, py::arg("vertices") = e.vertices,
               py::arg("targets") = e.targets, py::arg("target_files") = e.targetFiles,
               py::arg("clip_files") = e.clipFiles, py::arg("neutral_file") = e.neutralFile,
               py::arg("dequantized") = e.dequantized, py::arg("files") = filesOf(e.files));
    return outcome(r, d, diag);
}

py::tuple animate(const std::string& input, const std::string& output, const std::string& mesh, bool replace,
                  const py::dict& options) {
    Diagnostics diag;
    auto values = tableValues(options);
    if (!values) return outcome(Result<Unit>(values.error()), py::none(), diag);
    AnimateRequest request;
    request.input = input, request.output = output, request.select.mesh = mesh;
    request.merge = replace ? ClipMerge::Replace : ClipMerge::Keep;
    request.options = values.value();
    Result<AnimateResult> r = Error{};
    {
        py::gil_scoped_release release;
        r = runAnimate(request, diag);
    }
    if (!r) return outcome(r, py::none(), diag);
    const AnimateReport& a = r.value().report;
    py::dict d(py::arg("mesh") = a.mesh, py::arg("added") = a.added, py::arg("removed") = a.removed,
               py::arg("channels_removed") = a.channelsRemoved, py::arg("files") = filesOf(a.files));
    return outcome(r, d, diag);
}

py::tuple targets(const std::string& input, const std::string& output, const std::string& mesh,
                  const std::vector<std::string>& add, const std::vector<std::string>& replace,
                  const std::vector<std::string>& remove, const std::vector<std::string>& rename,
                  const std::vector<std::string>& renameMaps, const std::string& reorder, double scale,
                  const std::vector<std::string>& combine, const std::vector<std::string>& addVisemes,
                  const py::dict& options) {
    Diagnostics diag;
    auto limits = limitsOf(options);
    if (!limits) return outcome(Result<Unit>(limits.error()), py::none(), diag);
    TargetsRequest request;
    request.input = input, request.output = output, request.select.mesh = mesh;
    request.add = add, request.replace = replace, request.remove = remove, request.rename = rename;
    request.renameMaps = renameMaps, request.reorder = reorder, request.scale = float(scale);
    request.combine = combine, request.addVisemes = addVisemes;
    request.limits = limits.value();
    auto r = runTargets(request, diag);
    if (!r) return outcome(r, py::none(), diag);
    const TargetsReport& t = r.value();
    py::dict d(py::arg("mesh") = t.mesh, py::arg("before") = t.before, py::arg("after") = t.after,
               py::arg("clips_remapped") = t.clipsRemapped, py::arg("files") = filesOf(t.files));
    return outcome(r, d, diag);
}

// The report of a failed build (the same writer as a successful one's): for build(report=...).
std::string failureReport(const std::string& output, const std::string& kind, const std::string& file, int line,
                          const std::string& message, const std::string& hint) {
    Error e{errorKindFromName(kind), file, line, message, hint};
    BuildReportInput in;
    in.output = output;
    in.error = &e;
    in.exitCode = exitCodeOf(e.kind);
    return buildReportJson(in);
}

// build(report=...): the report's path checked before the build as `morphkit build --report`'s is
// (checkReportPath), and against the inputs. None, or the error.
py::object checkReport(const std::string& report, const std::string& output, const std::vector<std::string>& inputs) {
    auto ok = checkReportPath(report, output);
    if (ok) ok = checkOutputsNotInputs({report}, inputs);
    if (ok) return py::none();
    Error e = ok.error();
    e.option = "report";
    return errorDict(e);
}

py::list targetsInFolder(const std::string& dir, const std::string& neutral, const std::vector<std::string>& exclude) {
    auto listed = targetsInDir(dir, neutral, exclude);
    py::list out;
    if (!listed) {
        out.append(errorDict(listed.error()));
        return out;
    }
    for (const auto& t : listed.value()) out.append(py::make_tuple(t.name, t.path));
    return out;
}

// The option table for the wrapper: keyword names, defaults, help (Python's spelling), where allowed.
py::list optionTable() {
    py::list rows;
    for (const auto& spec : buildOptionTable()) {
        if (!(spec.scopes & kPython)) continue;
        py::dict d;
        d["key"] = spec.key;
        d["name"] = optionPythonName(spec);
        d["type"] = int(spec.type);
        d["default"] = std::visit([](const auto& v) { return py::cast(v); }, optionDefault(spec));
        d["choices"] = spec.choices;
        d["min"] = spec.min;
        d["max"] = spec.max;
        d["help"] = optionHelp(spec, pythonSpelling);
        d["group"] = spec.group;
        d["in_rig_file"] = bool(spec.scopes & kRigFile);
        d["rig_override"] = spec.rigOverride;
        d["limit"] = spec.group.rfind("Limits", 0) == 0;
        d["path"] = spec.type == OptionType::Path;  // str or os.PathLike in Python
        d["commands"] = optionCommandNames(spec.commands);
        rows.append(d);
    }
    return rows;
}

// A batch (docs/batch.md): the manifest file, or `text` (its lines) with paths relative to `root`.
// Returns (error, [report line JSON, ...] in manifest order, []); the jobs run with the GIL released.
// `lines`: only those; `cores`: 0 for the hardware's (Dask gives each worker its share).
py::tuple batch(const std::string& manifest, const std::string& text, const std::string& root, double jobs,
                bool force, const std::vector<double>& lines, double jobTimeout, double jobMemory, double cores) {
    Diagnostics none;
    if (!text.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_directory(root, ec)) {
            Error e{ErrorKind::Input, root, 0, "is not a folder", "give the folder the requests' paths are relative to"};
            e.option = "root";
            return outcome(Result<Unit>(e), py::none(), none);
        }
    }
    Result<BatchPlan> plan = text.empty() ? planBatch(manifest) : Result<BatchPlan>(planBatchText(text, manifest, root));
    if (!plan) return outcome(plan, py::none(), none);
    auto options = batchRunOptions(plan.value(), BatchRunNumbers{jobs, cores, jobTimeout, jobMemory, lines});
    if (!options) return outcome(options, py::none(), none);
    if (plan.value().jobs.empty()) {
        Error e{ErrorKind::Usage, manifest, 0, "no valid line (" + std::to_string(plan.value().lines) + " lines)",
                plan.value().invalid.empty() ? "" : plan.value().invalid.front().message};
        return outcome(Result<Unit>(e), py::none(), none);
    }
    options.value().force = force;
    std::vector<JobResult> results;
    {
        py::gil_scoped_release release;
        results = runBatch(plan.value(), options.value());
    }
    py::list out;
    for (const auto& r : results) out.append(jobReportJson(r));
    return outcome(Result<Unit>(Unit{}), out, none);
}

// The manifest's valid lines and the invalid lines' report lines (Dask submits one task per valid line).
py::tuple batchPlan(const std::string& manifest) {
    Diagnostics none;
    auto plan = planBatch(manifest);
    if (!plan) return outcome(plan, py::none(), none);
    py::list valid, invalid;
    for (const auto& j : plan.value().jobs) valid.append(j.line);
    for (const auto& r : runBatch(BatchPlan{plan.value().manifest, plan.value().root, 0, {}, plan.value().invalid}, {}))
        invalid.append(jobReportJson(r));
    return outcome(Result<Unit>(Unit{}), py::make_tuple(valid, invalid), none);
}

PYBIND11_MODULE(_morphkit, m) {
    m.doc() = "morphkit's C++ core; use the `morphkit` package, not this module.";
    m.attr("version") = kVersion;
    m.def("build_files", &buildFiles);
    m.def("build_arrays", &buildArrays);
    m.def("build_rig", &buildRig);
    m.def("inspect", &inspect);
    m.def("sample", &sample);
    m.def("validate", &validate);
    m.def("option_table", &optionTable);
    m.def("extract", &extract);
    m.def("animate", &animate);
    m.def("targets", &targets);
    m.def("targets_in_dir", &targetsInFolder);
    m.def("failure_report", &failureReport);
    m.def("check_report", &checkReport);
    m.def("batch", &batch);
    m.def("batch_plan", &batchPlan);
}
