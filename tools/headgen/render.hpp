// Tiny software rasterizer for looking at the generated head (z-buffer,
// per-pixel Lambert shading with interpolated normals, 2x2 supersampling).
#pragma once

#include "head.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace morphkit::headgen {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  ///< width * height * 3, row-major, top row first

    Image() = default;
    Image(int w, int h, std::uint8_t gray = 255);
};

struct RenderOptions {
    int size = 256;        ///< output is size x size pixels
    double yawDeg = 0.0;   ///< rotation of the head about +Y (0 = front view)
    int supersample = 2;
    double halfExtent = 0.15;   ///< metres visible above/below the view centre
    double centerX = 0.0;       ///< view centre (before the yaw rotation)
    double centerY = -0.02;
};

Image renderHead(const HeadMesh& mesh, const std::vector<Vec3>& positions,
                 const RenderOptions& options);

/// Copies `src` into `dst` with its top-left corner at (x, y).
void blit(Image& dst, const Image& src, int x, int y);

/// Draws `text` with the stb_easy_font bitmap font (scale = pixel size).
void drawText(Image& img, int x, int y, const std::string& text, int scale,
              std::uint8_t r, std::uint8_t g, std::uint8_t b);

bool writePng(const std::string& path, const Image& img);

/// The eyes material's diffuse texture (kEyeTextureFile, map_Kd in the MTL): pupil, iris with
/// radial streaks and a dark limbus, sclera. Each eyeball's texcoords span half the width
/// (longitude) and the full height (latitude: the pupil pole on the top row), so a row is one
/// angle from the pupil: row y covers 180 * (y + 0.5) / height degrees. Deterministic.
Image eyeTexture();

}  // namespace morphkit::headgen
