// Babylon.js loads EXT_meshopt_compression's decoder as a classic script that must leave a global
// MeshoptDecoder behind (by default from cdn.babylonjs.com, which this project never reaches).
// babylon.js has already set that global to three.js's vendored copy of meshoptimizer's decoder
// (the pinned node_modules); this file only has to load.
