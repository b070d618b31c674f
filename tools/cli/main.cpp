// morphkit: same-topology OBJ expression meshes -> glTF 2.0 morph targets and weight animation.
#include <csignal>
#include "cli.hpp"
#include "output_options.hpp"
#include "table_options.hpp"

#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>

namespace {

// The help of the command being parsed: its flags are what a parse error is about.
std::string commandHelp(const CLI::App& app) {
    for (const CLI::App* sub : app.get_subcommands())
        if (sub->parsed()) return "morphkit " + sub->get_name() + " --help";
    return "morphkit --help";
}

// Each unknown argument named first, with the table's nearest flags ("did you mean").
int unknownArguments(const CLI::App& app, const CLI::ExtrasError& e) {
    std::vector<std::string> extras;
    for (const CLI::App* sub : app.get_subcommands())
        if (sub->parsed()) extras = sub->remaining();
    if (extras.empty()) extras = app.remaining();
    for (const auto& arg : extras) {
        std::string near;
        if (arg.rfind("--", 0) == 0)
            for (const auto& key : morphkit::similarOptionKeys(arg.substr(0, arg.find('=')), morphkit::kCommandLine,
                                                               morphkit::cli::cliSpelling))
                near += (near.empty() ? " (did you mean " : " or ") + morphkit::cli::cliSpelling(*morphkit::findBuildOption(key));
        std::fprintf(stderr, "morphkit: error: %s %s%s%s\n", arg.rfind("-", 0) == 0 ? "unknown option" : "unexpected argument",
                     arg.c_str(), near.c_str(), near.empty() ? "" : "?)");
    }
    if (extras.empty()) std::fprintf(stderr, "morphkit: error: %s\n", e.what());
    std::fprintf(stderr, "morphkit: hint: see '%s'\n", commandHelp(app).c_str());
    return morphkit::cli::kUsage;
}

// CLI11's option column without its "Needs:"/"Excludes:" notes (issue 25: `--progress Excludes:
// --no-progress` is noise; the help sentence says what goes with what, and the error names it).
class HelpFormatter : public CLI::Formatter {
public:
    std::string make_option_opts(const CLI::Option* opt) const override {
        std::stringstream out;
        if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
        if (opt->get_type_size() == 0) return {};
        if (!opt->get_type_name().empty()) out << " " << get_label(opt->get_type_name());
        if (!opt->get_default_str().empty()) out << "=" << opt->get_default_str();
        if (opt->get_required()) out << " " << get_label("REQUIRED");
        return out.str();
    }
};

}  // namespace

int main(int argc, char** argv) {
    using namespace morphkit::cli;
    useHugePages(argc, argv);
    escapeTerminalControls();
    // A write past `ulimit -f` then fails with EFBIG, an output error (exit 4) whose temporaries are
    // removed, instead of SIGXFSZ killing the process (CPython ignores it too).
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"morphkit: turns a neutral OBJ and one OBJ per expression into a glTF 2.0 file with morph "
                 "targets and weight animation.",
                 "morphkit"};
    app.formatter(std::make_shared<HelpFormatter>());  // before the subcommands: they inherit it
    app.set_version_flag("--version", std::string("morphkit ") + morphkit::kVersion);
    app.require_subcommand(1);
    app.footer("Examples:\n"
               "  morphkit build samples/head/neutral.obj --targets-dir samples/head --frames 24 -o head.glb\n"
               "  morphkit inspect head.glb\n"
               "  morphkit sample head.glb --format json\n"
               "  morphkit validate --warnings-as-errors head.glb\n"
               "Run 'morphkit COMMAND --help' for a command's options.\n"
               "Exit codes: 0 ok, 1 internal error, 2 usage, 3 input, 4 output, 5 warnings with "
               "--warnings-as-errors, 6 a tool the command runs (Node.js) is missing.");
    int exitCode = kOk;
    addBuildCommand(app, exitCode);
    addInspectCommand(app, exitCode);
    addSampleCommand(app, exitCode);
    addViewCommand(app, exitCode);
    addExtractCommand(app, exitCode);
    addAnimateCommand(app, exitCode);
    addTargetsCommand(app, exitCode);
    addValidateCommand(app, exitCode);
    addOptionsCommand(app, exitCode);
    addBatchCommand(app, exitCode);
    addOutputOptions(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ExtrasError& e) {
        return unknownArguments(app, e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "morphkit: error: %s\nmorphkit: hint: see '%s'\n", e.what(), commandHelp(app).c_str());
        return kUsage;
    } catch (const std::bad_alloc&) {
        // Not a bug: the input asked for more memory than this process may have (ulimit -v, a
        // container's limit). Outputs are written through temporaries, so none is left half-written.
        std::fprintf(stderr,
                     "morphkit: error: out of memory: the input needs more memory than this process may use\n"
                     "morphkit: hint: raise the memory limit (ulimit -v, the container's), or keep the input limits "
                     "at their defaults (docs/limits.md)\n");
        return kInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "morphkit: internal error: %s (please report this)\n", e.what());
        return kInternal;
    }
    return finalExitCode(exitCode);
}
