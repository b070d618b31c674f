// Build requests that start from a rig file (morphkit/options.hpp): the rig file holds the options,
// a front end may only override how the build runs (threads, fsync) and the input limits.
#include "morphkit/options.hpp"
#include "morphkit/rig.hpp"

namespace morphkit {

Result<BuildRequest> rigBuildRequest(const std::string& rigPath,
                                     const std::vector<std::pair<std::string, OptionValue>>& overrides) {
    BuildRequest limits;  // the overrides alone: the limits the rig file itself is read with
    for (const auto& [key, value] : overrides) {
        const OptionSpec* spec = findBuildOption(key);
        if (spec && !spec->rigOverride) {
            Error e{ErrorKind::Usage, "", 0, "is not taken with a rig file: the rig file holds it",
                    "set it in the rig file (docs/rig.md), or build without one"};
            e.option = key;
            return e;
        }
        if (auto ok = setBuildOption(limits, key, value); !ok) return ok.error();
    }
    auto rig = loadRigFile(rigPath, limits.build.build.limits);
    if (!rig) return rig.error();
    BuildRequest request;
    request.build = std::move(rig.value());
    for (const auto& [key, value] : overrides)
        if (auto ok = setBuildOption(request, key, value); !ok) return ok.error();
    return request;
}

}  // namespace morphkit
