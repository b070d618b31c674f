// Table options as CLI11 flags (table_options.hpp), and the limit options of the other commands.
#include "table_options.hpp"

#include "limit_options.hpp"

namespace morphkit::cli {
namespace {

// A placeholder for --help: the row's own, the names of a choice, else the kind of value.
std::string placeholder(const OptionSpec& spec) {
    if (!spec.typeName.empty()) return spec.typeName;
    switch (spec.type) {
        case OptionType::Choice: {
            std::string names;
            for (const auto& n : spec.choices) names += (names.empty() ? "" : "|") + n;
            return names;
        }
        case OptionType::Integer: return "INT";
        case OptionType::Number: return "NUMBER";
        case OptionType::Path: return "FILE";
        default: return "TEXT";
    }
}

// The value's text, or throws the library's message (CLI11 reports it as a usage error, exit 2).
OptionValue parsed(const OptionSpec& spec, const std::string& text) {
    auto value = parseOptionText(spec, text);
    if (!value) {
        const Error e = spelledError(value.error(), cliSpelling);
        throw CLI::ValidationError(e.message + (e.advice.empty() ? "" : " (" + e.advice + ")"));
    }
    return value.value();
}

// Adds the flag; `store` receives each checked value.
CLI::Option* addOption(CLI::App* cmd, const OptionSpec& spec, std::function<void(const OptionValue&)> store) {
    const std::string help = optionHelp(spec, cliSpelling);
    CLI::Option* opt = nullptr;
    if (spec.type == OptionType::Flag) {
        opt = cmd->add_flag_function(
            cliSpelling(spec), [store](int64_t count) { store(count > 0); }, help);
    } else if (spec.type == OptionType::PathList) {
        opt = cmd->add_option_function<std::vector<std::string>>(
                     cliSpelling(spec),
                     [spec, store](const std::vector<std::string>& paths) {
                         for (const auto& p : paths) store(parsed(spec, p));
                     },
                     help)
                  ->expected(1)
                  ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    } else {
        opt = cmd->add_option_function<std::string>(
            cliSpelling(spec), [spec, store](const std::string& text) { store(parsed(spec, text)); }, help);
        // The default shows when it is a value one could give (0 for "off" is not).
        const OptionValue def = optionDefault(spec);
        const std::string text = optionValueText(def);
        if (!text.empty() && checkOptionValue(spec, def)) opt->default_str(text);
    }
    if (spec.type != OptionType::Flag) opt->type_name(placeholder(spec));
    if (!spec.group.empty()) opt->group(spec.group);
    return opt;
}

}  // namespace

std::string cliSpelling(const OptionSpec& spec) { return optionFlag(spec); }

std::optional<OptionValue> GivenOptions::get(const std::string& key) const {
    std::optional<OptionValue> last;
    for (const auto& [k, v] : values)
        if (k == key) last = v;
    return last;
}

void addTableOptions(CLI::App* cmd, const std::shared_ptr<GivenOptions>& given,
                     const std::function<bool(const OptionSpec&)>& which) {
    for (const auto& spec : buildOptionTable()) {
        if (!(spec.scopes & kCommandLine) || !which(spec)) continue;
        const std::string key = spec.key;
        addOption(cmd, spec, [given, key](const OptionValue& v) { given->values.emplace_back(key, v); });
    }
}

// The limit options of inspect, sample, validate, extract and targets: the table's limit rows that
// name the command.
void addLimitOptions(CLI::App* cmd, Limits& limits, OptionCommand command) {
    for (const auto& spec : buildOptionTable()) {
        if (!(spec.commands & command) || !(spec.scopes & kCommandLine)) continue;
        Limits* target = &limits;
        addOption(cmd, spec, [spec, target](const OptionValue& v) {
            BuildFileOptions holder;  // the row binds to a build's limits
            holder.build.limits = *target;
            spec.set(holder, v);
            *target = holder.build.limits;
        });
    }
}

}  // namespace morphkit::cli
