// The option table (docs/design.md, "One option table"): every option of `morphkit build` once, with
// its key, type, default, range or names, help text and where it may appear. The CLI's flags and
// --help, the rig file's `options` and `animation` members (reading and writing), Python's keyword
// arguments and the build report's `options` echo all come from here; schema/rig.schema.json is
// checked against it by a test (tests/options_test.cpp). Adding an option is one row here plus the
// code that uses the field.
//
// Errors about an option carry its key (Error::option) and the offending value; each front end
// spells the key its own way: `--position-bits` (CLI), `position_bits=` (Python), the JSON pointer
// `/options/positionBits` (rig file).
#pragma once

#include "morphkit/build.hpp"

#include <functional>
#include <set>
#include <variant>

namespace morphkit {

// Where an option may appear (a bit set).
enum OptionScope : unsigned {
    kCommandLine = 1u,  // a flag of `morphkit build`
    kRigFile = 2u,      // a member of a rig file's `options` or `animation` object (docs/rig.md)
    kPython = 4u,       // a keyword argument of morphkit.build()
    kEveryFrontEnd = kCommandLine | kRigFile | kPython,
};

// Which commands take an option (a bit set): build takes every row but validate's limit; animate
// its clip and limit rows; the other commands only the limits that bound what they read. Each front
// end asks the row (CLI flags, Python keywords, batch manifest members), so a limit is named once.
enum OptionCommand : unsigned {
    kBuildCommand = 1u,
    kAnimateCommand = 2u,
    kInspectCommand = 4u,
    kSampleCommand = 8u,
    kValidateCommand = 16u,
    kExtractCommand = 32u,
    kTargetsCommand = 64u,
};
// The commands' names ("build", "animate", ...) of a bit set, in the enum's order.
MORPHKIT_API std::vector<std::string> optionCommandNames(unsigned commands);

enum class OptionType {
    Flag,      // true/false; a flag on the command line
    Integer,   // whole number within [min, max]
    Number,    // finite real within [min, max] (or (min, max] with minExclusive)
    Choice,    // one of `choices`
    Text,      // any string
    Path,      // a file path (a rig file's are relative to it)
    PathList,  // repeatable path (--capture)
    Interval,  // two numbers START:END (--trim)
};

// One option's value as a front end hands it over. Integer options are int64_t, Number double,
// Flag bool, Choice/Text/Path std::string, PathList a vector of strings, Interval two doubles.
using OptionValue = std::variant<bool, int64_t, double, std::string, std::vector<std::string>, std::vector<double>>;

struct OptionSpec {
    std::string key;        // camelCase: the rig file's member, the report echo's key
    std::string flag;       // the CLI flag without "--" (kebab-case; differs from the key only for captures)
    OptionType type = OptionType::Text;
    unsigned scopes = kEveryFrontEnd;
    std::string rigSection;  // "options" or "animation" when kRigFile is in scopes
    double min = 0, max = 0;  // Integer/Number: the range (min == max == 0: any finite value)
    bool minExclusive = false;  // Number: min itself is refused ("a positive number")
    std::vector<std::string> choices;  // Choice: the names, the default among them
    std::string help;        // one sentence or two, for --help and docstrings; units named
    std::string advice;      // the hint of an out-of-range error, when more can be said than the range
    std::string group;       // the --help section
    std::string typeName;    // --help's placeholder (N, FPS, FILE.json); empty: from the type
    std::string needs;       // another option's key this one applies with (see needsIsError)
    bool needsIsError = false;  // given without `needs`: an error (true) or a warning that it is ignored
    std::string excludes;    // an option's key that cannot be given with this one
    bool rigOverride = false;  // may be given with a rig file, overriding it (threads, fsync, limits)
    unsigned commands = kBuildCommand;  // OptionCommand bits
    std::function<OptionValue(const BuildFileOptions&)> get;
    std::function<void(BuildFileOptions&, const OptionValue&)> set;  // the value was checked
};

// The table, in --help order (which is also the rig file's member order).
MORPHKIT_API const std::vector<OptionSpec>& buildOptionTable();
MORPHKIT_API const OptionSpec* findBuildOption(const std::string& key);
// The keys within `scope` closest to `unknown` (edit distance, at most 3 of them), for "did you
// mean"; `spell` turns a key into the front end's spelling before comparing.
MORPHKIT_API std::vector<std::string> similarOptionKeys(const std::string& unknown, unsigned scope,
                                                        const std::function<std::string(const OptionSpec&)>& spell);

// Spellings: --position-bits, position_bits.
MORPHKIT_API std::string optionFlag(const OptionSpec& spec);
MORPHKIT_API std::string optionPythonName(const OptionSpec& spec);
MORPHKIT_API OptionValue optionDefault(const OptionSpec& spec);
// The option's value in `options` is its default (the rig writer leaves it out; checks skip it).
MORPHKIT_API bool isOptionDefault(const OptionSpec& spec, const BuildFileOptions& options);
// `text` (a help text, an error's message or advice) with each {key} of a table row spelled by the
// front end: "{quantize}" -> "--quantize" (CLI), "quantize=" (Python).
using OptionSpelling = std::function<std::string(const OptionSpec&)>;
MORPHKIT_API std::string spellOptions(const std::string& text, const OptionSpelling& spell);
MORPHKIT_API std::string optionHelp(const OptionSpec& spec, const OptionSpelling& spell);
// An error or warning as a front end shows it: the option's spelling before the message, every
// {key} spelled. Leaves errors without an option as they are (but for {key}s).
MORPHKIT_API Error spelledError(Error e, const OptionSpelling& spell);
// A key as the front end spells it; keys outside the table (a command's own arguments such as
// "split") are spelled as a row with that key would be.
MORPHKIT_API std::string spellKey(const std::string& key, const OptionSpelling& spell);
MORPHKIT_API Warning spelledWarning(Warning w, const OptionSpelling& spell);
// A value as text (--help defaults, messages): 14, 0.001, true, "meshopt", a:b.
MORPHKIT_API std::string optionValueText(const OptionValue& value);

// Parses a command-line argument for `spec` (numbers strictly, "START:END" for an interval) and
// checks it. Errors carry spec.key in Error::option.
MORPHKIT_API Result<OptionValue> parseOptionText(const OptionSpec& spec, const std::string& text);
// The value is of the spec's type, within its range, one of its names. Integers given as a whole
// double are accepted (JSON and Python have one number type).
MORPHKIT_API Result<OptionValue> checkOptionValue(const OptionSpec& spec, const OptionValue& value);

// A build request being assembled by a front end: the options and which keys were given.
struct BuildRequest {
    BuildFileOptions build;
    std::set<std::string> given;  // the option keys a front end set (for needs/excludes, rig overrides)
    std::vector<std::string> engineChanges;  // what build.targetEngine's preset changed, in words
};

// Checks `value` and stores it; records the key as given. Unknown keys are usage errors.
MORPHKIT_API Result<Unit> setBuildOption(BuildRequest& request, const std::string& key, const OptionValue& value);
// The rules between options, once every option is set: excludes, needs (errors, and the warnings
// for options that only apply with another, into `diag`), --fps for a capture's frame column, then
// the target-engine preset (build.targetEngine, then cleared; its changes in engineChanges). Called by
// every front end before the build starts.
MORPHKIT_API Result<Unit> finishBuildRequest(BuildRequest& request, Diagnostics& diag);
// The target-engine preset of options.targetEngine applied to the options (then cleared): what it
// changed, in words. Nothing when targetEngine is empty.
MORPHKIT_API Result<std::vector<std::string>> applyTargetEngine(BuildFileOptions& options);
// Every table value of `options` within its range (for a BuildFileOptions made in C++ directly).
MORPHKIT_API Result<Unit> checkOptionRanges(const BuildFileOptions& options);

// A build from a rig file with a front end's overrides: only rows with rigOverride (threads, fsync,
// the limits) may be given; any other is a usage error naming it, since the rig file holds it.
MORPHKIT_API Result<BuildRequest> rigBuildRequest(const std::string& rigPath,
                                                  const std::vector<std::pair<std::string, OptionValue>>& overrides);

// The options echo of the build report: every table option's key and value.
MORPHKIT_API std::vector<std::pair<std::string, OptionValue>> optionEcho(const BuildFileOptions& options);

// One name table per enum of the options (the names the CLI, rig files and Python use).
MORPHKIT_API const char* normalsModeName(NormalsMode mode);
MORPHKIT_API std::optional<NormalsMode> normalsModeFromName(const std::string& name);
MORPHKIT_API const char* sparseModeName(SparseMode mode);
MORPHKIT_API std::optional<SparseMode> sparseModeFromName(const std::string& name);
MORPHKIT_API const char* compressionName(Compression mode);
MORPHKIT_API std::optional<Compression> compressionFromName(const std::string& name);
MORPHKIT_API const char* morphRoundingName(MorphRounding mode);
MORPHKIT_API std::optional<MorphRounding> morphRoundingFromName(const std::string& name);
MORPHKIT_API const char* meshoptExtensionName(MeshoptExtension extension);
MORPHKIT_API std::optional<MeshoptExtension> meshoptExtensionFromName(const std::string& name);
MORPHKIT_API const char* weightOutputsName(WeightOutputs outputs);
MORPHKIT_API std::optional<WeightOutputs> weightOutputsFromName(const std::string& name);

}  // namespace morphkit
