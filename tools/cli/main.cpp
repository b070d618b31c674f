// morphkit: same-topology OBJ expression meshes -> glTF 2.0 morph targets and weight animation.
#include "cli.hpp"
#include "output_options.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    using namespace morphkit::cli;
    useHugePages(argc, argv);
    CLI::App app{"morphkit: turns a neutral OBJ and one OBJ per expression into a glTF 2.0 file with morph "
                 "targets and weight animation.",
                 "morphkit"};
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
    addOutputOptions(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "morphkit: error: %s\nmorphkit: hint: see 'morphkit --help'\n", e.what());
        return kUsage;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "morphkit: internal error: %s (please report this)\n", e.what());
        return kInternal;
    }
    return finalExitCode(exitCode);
}
