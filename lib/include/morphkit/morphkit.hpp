// morphkit's library API, everything at once. Each header is one thing a user does:
//
//   build       morphkit/build.hpp     buildFile (OBJ files, a rig file), buildFromArrays (memory)
//               morphkit/options.hpp   the option table, BuildRequest: what every option is and checks
//               morphkit/rig.hpp       rig files and rig operations (in-betweens, correctives, splits, mirrors)
//               morphkit/import.hpp    the build's stages for a custom pipeline: importRig, encodeAsset
//   clips       morphkit/animation.hpp timelines, curves, baking; sampleFile (what `sample` prints)
//               morphkit/capture.hpp   face-capture takes, name mapping, the key fitter
//               morphkit/pointer.hpp   KHR_animation_pointer: per-target weight channels
//               morphkit/speech.hpp    TTS visemes and lip-sync cues: readers, viseme tables, curves
//   edit        morphkit/commands.hpp  extract / animate / targets requests (over edit.hpp)
//   batch       morphkit/batch.hpp     manifests of requests run in parallel, incremental, fault-isolated
//   look        morphkit/inspect.hpp   inspectFile, readGltfBundle (validate's input)
//               morphkit/engines.hpp   engine presets and what an engine plays differently
//   report      morphkit/reports.hpp   the JSON reports, exit codes
//   write       morphkit/files.hpp     EncodedFile, the input-versus-output checks, atomic writes
//   data        morphkit/types.hpp     the plain structs every stage reads and writes; Result, Error
//
// Stages return errors as values; warnings go to the caller's Diagnostics. Nothing here prints.
// The stage internals (OBJ parsing, deltas, quantisation, codecs) live in headers under lib/src and
// are not installed.
#pragma once

#include "morphkit/types.hpp"
#include "morphkit/version.hpp"

#include "morphkit/build.hpp"
#include "morphkit/options.hpp"
#include "morphkit/rig.hpp"
#include "morphkit/import.hpp"

#include "morphkit/animation.hpp"
#include "morphkit/capture.hpp"
#include "morphkit/pointer.hpp"
#include "morphkit/speech.hpp"

#include "morphkit/commands.hpp"
#include "morphkit/edit.hpp"
#include "morphkit/batch.hpp"

#include "morphkit/inspect.hpp"
#include "morphkit/engines.hpp"

#include "morphkit/reports.hpp"
#include "morphkit/files.hpp"
