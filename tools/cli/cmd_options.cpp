// `morphkit options`: the library's option table (morphkit/options.hpp) as JSON, for scripts, docs
// and the test that checks every front end against it (tests/e2e/options.test.mjs).
#include "cli.hpp"
#include "table_options.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace morphkit::cli {
namespace {

const char* typeName(OptionType t) {
    switch (t) {
        case OptionType::Flag: return "flag";
        case OptionType::Integer: return "integer";
        case OptionType::Number: return "number";
        case OptionType::Choice: return "choice";
        case OptionType::Text: return "text";
        case OptionType::Path: return "path";
        case OptionType::PathList: return "pathList";
        case OptionType::Interval: return "interval";
    }
    return "text";
}

nlohmann::json rowJson(const OptionSpec& s) {
    nlohmann::json j{{"key", s.key},
                     {"flag", optionFlag(s)},
                     {"python", optionPythonName(s)},
                     {"type", typeName(s.type)},
                     {"default", std::visit([](const auto& v) { return nlohmann::json(v); }, optionDefault(s))},
                     {"commandLine", (s.scopes & kCommandLine) != 0},
                     {"rigFile", (s.scopes & kRigFile) != 0},
                     {"pythonKeyword", (s.scopes & kPython) != 0},
                     {"rigSection", s.rigSection},
                     {"rigOverride", s.rigOverride},
                     {"animate", (s.commands & kAnimateCommand) != 0},
                     {"commands", optionCommandNames(s.commands)},
                     {"help", optionHelp(s, cliSpelling)},
                     // A rig file names the other options by their keys (its own members).
                     {"rigHelp", optionHelp(s, [](const OptionSpec& o) { return "\"" + o.key + "\""; })},
                     {"group", s.group}};
    if (s.type == OptionType::Integer || s.type == OptionType::Number)
        j["range"] = {{"min", s.min}, {"max", s.max}, {"minExclusive", s.minExclusive}};
    if (!s.choices.empty()) j["choices"] = s.choices;
    if (!s.needs.empty()) j["needs"] = {{"key", s.needs}, {"isError", s.needsIsError}};
    if (!s.excludes.empty()) j["excludes"] = s.excludes;
    return j;
}

}  // namespace

void addOptionsCommand(CLI::App& app, int& exitCode) {
    CLI::App* cmd = app.add_subcommand(
        "options", "Print the option table every front end reads (CLI flags, rig file keys, Python keywords) as JSON");
    cmd->callback([&exitCode]() {
        nlohmann::json rows = nlohmann::json::array();
        for (const auto& spec : buildOptionTable()) rows.push_back(rowJson(spec));
        std::printf("%s\n", rows.dump(2).c_str());
        exitCode = kOk;
    });
}

}  // namespace morphkit::cli
