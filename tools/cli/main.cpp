// morphkit: same-topology OBJ expression meshes -> glTF 2.0 morph targets and weight animation.
#include "cli.hpp"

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
    app.footer("Run 'morphkit COMMAND --help' for a command's options.\n"
               "Exit codes: 0 ok, 1 internal error, 2 usage, 3 input, 4 output.");
    int exitCode = kOk;
    addBuildCommand(app, exitCode);
    addInspectCommand(app, exitCode);
    addSampleCommand(app, exitCode);
    addViewCommand(app, exitCode);
    addExtractCommand(app, exitCode);
    addAnimateCommand(app, exitCode);
    addTargetsCommand(app, exitCode);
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
    return exitCode;
}
