// Engine presets (docs/engines.md): which of morphkit's output features an engine reads correctly,
// as measured on the engines' own importers, and the build options that keep to those.
#pragma once

#include "morphkit/build.hpp"
#include "morphkit/inspect.hpp"

#include <optional>
#include <string>
#include <vector>

namespace morphkit {

// web: three.js 0.187 and Babylon.js 9.33 (both read every mode); blender: Blender 3.4.1's glTF
// importer (Debian 12); assimp: assimp 5.2.5 (Debian 12's libassimp).
enum class Engine { Web, Blender, Assimp };

// "web", "blender", "assimp"; nullopt for anything else.
MORPHKIT_API std::optional<Engine> engineFromName(const std::string& name);
MORPHKIT_API const char* engineName(Engine engine);
MORPHKIT_API std::vector<std::string> engineNames();
// The engine and the version measured, for messages: "Blender 3.4.1".
MORPHKIT_API const char* engineLabel(Engine engine);

// The LINEAR rate of the presets that bake: every clip resampled at this many frames per second
// (keys that linear interpolation reproduces within AnimationOptions::bakeTolerance are dropped).
inline constexpr double kPresetBakeFps = 60.0;

// Sets the options `engine` reads correctly. Where it misreads CUBICSPLINE weights (blender,
// assimp): timeline and --frames clips are baked to LINEAR keys at kPresetBakeFps (when
// animation.bakeFps is 0; STEP clips stay STEP) and capture takes fitted with FitMode::Linear.
// Options already chosen that the engine misreads (blender: --compress meshopt/draco; assimp:
// --quantize, any --compress) are a Usage error naming the engine and the feature, never silently
// changed. Returns one line per option set, for a verbose listing.
MORPHKIT_API Result<std::vector<std::string>> applyEnginePreset(Engine engine, BuildOptions& build, ClipInputs& clips);

// What in an inspected file `engine` misreads: one warning per feature (file = report.file).
MORPHKIT_API std::vector<Warning> engineWarnings(const InspectReport& report, Engine engine);

}  // namespace morphkit
