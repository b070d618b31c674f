#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#include <stb_easy_font.h>

namespace morphkit::headgen {
namespace {

constexpr double kPi = 3.14159265358979323846;

double toLinear(double c) { return std::pow(c, 2.2); }
double toSrgb(double c) { return std::pow(std::min(1.0, std::max(0.0, c)), 1.0 / 2.2); }

Vec3 srgbToLinear(const Vec3& c) { return Vec3(toLinear(c.x), toLinear(c.y), toLinear(c.z)); }

// Base colour (sRGB) of a fragment: material colour; the eyes get a
// procedural iris/pupil from their texture coordinate (v = 1 at the pupil).
Vec3 baseColor(const HeadMesh& m, int material, const Vec2& uv) {
    if (material == kEyes) {
        const double th = (1.0 - uv.y) * kPi;  // angle from the eye's forward axis
        if (th < 0.17) return Vec3(0.03, 0.03, 0.03);
        if (th < 0.44) {
            const double t = (th - 0.17) / 0.27;
            const Vec3 inner(0.45, 0.30, 0.16), outer(0.22, 0.14, 0.08);
            return inner + (outer - inner) * t;
        }
        if (th < 0.48) return Vec3(0.40, 0.34, 0.30);
        return Vec3(0.93, 0.91, 0.88);
    }
    return m.materialColors[static_cast<std::size_t>(material)];
}

}  // namespace

Image::Image(int w, int h, std::uint8_t gray)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, gray) {}

Image renderHead(const HeadMesh& m, const std::vector<Vec3>& pos, const RenderOptions& opt) {
    const int ss = std::max(1, opt.supersample);
    const int W = opt.size * ss, H = opt.size * ss;
    const auto normals = computeNormals(m, pos);

    // Camera: perspective, looking down -Z at the head from 1 m.
    const double dist = 1.0;
    const double targetY = opt.centerY;
    const double focal = (H * 0.5) * dist / opt.halfExtent;
    const double yaw = opt.yawDeg * kPi / 180.0;
    const double cy = std::cos(yaw), sy = std::sin(yaw);

    struct SV {
        double x, y, invZ;
        Vec3 n;
    };
    std::vector<SV> sv(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
        const Vec3& p = pos[i];
        const Vec3 q(p.x * cy + p.z * sy, p.y, -p.x * sy + p.z * cy);
        const Vec3& n = normals[i];
        const Vec3 nq(n.x * cy + n.z * sy, n.y, -n.x * sy + n.z * cy);
        const double zc = dist - q.z;
        sv[i] = {W * 0.5 + focal * (q.x - opt.centerX) / zc, H * 0.5 - focal * (q.y - targetY) / zc, 1.0 / zc, nq};
    }

    std::vector<double> zbuf(static_cast<std::size_t>(W) * H, 0.0);
    const Vec3 bg(0.90, 0.91, 0.93);
    std::vector<Vec3> color(static_cast<std::size_t>(W) * H, srgbToLinear(bg));

    const Vec3 key = glm::normalize(Vec3(-0.45, 0.55, 0.75));
    const Vec3 fill = glm::normalize(Vec3(0.7, 0.0, 0.5));
    const Vec3 view(0.0, 0.0, 1.0);
    const Vec3 halfKey = glm::normalize(key + view);

    for (const Face& f : m.faces) {
        for (int t = 0; t + 2 < f.count; ++t) {
            const Corner cs[3] = {f.c[0], f.c[t + 1], f.c[t + 2]};
            const SV& a = sv[cs[0].p];
            const SV& b = sv[cs[1].p];
            const SV& c = sv[cs[2].p];
            const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if (std::abs(area) < 1e-12) continue;
            const bool backFacing = area > 0.0;  // y points down on screen
            const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
            const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
            const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
            const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
            const Vec2 uva = m.texcoords[cs[0].t], uvb = m.texcoords[cs[1].t],
                       uvc = m.texcoords[cs[2].t];
            for (int py = y0; py <= y1; ++py) {
                for (int px = x0; px <= x1; ++px) {
                    const double X = px + 0.5, Y = py + 0.5;
                    double w0 = (b.x - X) * (c.y - Y) - (b.y - Y) * (c.x - X);
                    double w1 = (c.x - X) * (a.y - Y) - (c.y - Y) * (a.x - X);
                    double w2 = (a.x - X) * (b.y - Y) - (a.y - Y) * (b.x - X);
                    w0 /= area;
                    w1 /= area;
                    w2 /= area;
                    if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
                    const double iz = w0 * a.invZ + w1 * b.invZ + w2 * c.invZ;
                    const std::size_t idx = static_cast<std::size_t>(py) * W + px;
                    if (iz <= zbuf[idx]) continue;
                    zbuf[idx] = iz;
                    // perspective-correct attribute weights
                    const double p0 = w0 * a.invZ / iz, p1 = w1 * b.invZ / iz,
                                 p2 = w2 * c.invZ / iz;
                    Vec3 n = glm::normalize(p0 * a.n + p1 * b.n + p2 * c.n);
                    const Vec2 uv = p0 * uva + p1 * uvb + p2 * uvc;
                    Vec3 base = baseColor(m, f.material, uv);
                    double specAmt = f.material == kEyes ? 0.55 : (f.material == kLips ? 0.10 : 0.04);
                    double specPow = f.material == kEyes ? 90.0 : (f.material == kLips ? 30.0 : 12.0);
                    if (backFacing) {  // looking at the inside of a shell
                        n = -n;
                        base = m.materialColors[kMouth];
                        specAmt = 0.0;
                    }
                    const Vec3 lin = srgbToLinear(base);
                    const double diff = std::max(0.0, glm::dot(n, key));
                    const double diff2 = std::max(0.0, glm::dot(n, fill));
                    const double amb = 0.16 + 0.06 * n.y;
                    const double spec = specAmt * std::pow(std::max(0.0, glm::dot(n, halfKey)), specPow);
                    color[idx] = lin * (amb + 0.95 * diff + 0.28 * diff2) + Vec3(spec);
                }
            }
        }
    }

    Image img(opt.size, opt.size);
    for (int y = 0; y < opt.size; ++y) {
        for (int x = 0; x < opt.size; ++x) {
            Vec3 acc(0.0);
            for (int j = 0; j < ss; ++j)
                for (int i = 0; i < ss; ++i)
                    acc += color[static_cast<std::size_t>(y * ss + j) * W + (x * ss + i)];
            acc /= static_cast<double>(ss * ss);
            std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(y) * opt.size + x) * 3];
            px[0] = static_cast<std::uint8_t>(std::lround(255.0 * toSrgb(acc.x)));
            px[1] = static_cast<std::uint8_t>(std::lround(255.0 * toSrgb(acc.y)));
            px[2] = static_cast<std::uint8_t>(std::lround(255.0 * toSrgb(acc.z)));
        }
    }
    return img;
}

void blit(Image& dst, const Image& src, int x, int y) {
    for (int j = 0; j < src.height; ++j) {
        const int dy = y + j;
        if (dy < 0 || dy >= dst.height) continue;
        for (int i = 0; i < src.width; ++i) {
            const int dx = x + i;
            if (dx < 0 || dx >= dst.width) continue;
            for (int k = 0; k < 3; ++k)
                dst.rgb[(static_cast<std::size_t>(dy) * dst.width + dx) * 3 + k] =
                    src.rgb[(static_cast<std::size_t>(j) * src.width + i) * 3 + k];
        }
    }
}

void drawText(Image& img, int x, int y, const std::string& text, int scale, std::uint8_t r,
              std::uint8_t g, std::uint8_t b) {
    static char buffer[99999];
    std::vector<char> txt(text.begin(), text.end());
    txt.push_back('\0');
    const int quads = stb_easy_font_print(0.0f, 0.0f, txt.data(), nullptr, buffer, sizeof buffer);
    const float* v = reinterpret_cast<const float*>(buffer);
    for (int q = 0; q < quads; ++q) {
        const float* quad = v + q * 16;  // 4 vertices x (x, y, z, rgba)
        const float qx0 = std::min({quad[0], quad[4], quad[8], quad[12]});
        const float qx1 = std::max({quad[0], quad[4], quad[8], quad[12]});
        const float qy0 = std::min({quad[1], quad[5], quad[9], quad[13]});
        const float qy1 = std::max({quad[1], quad[5], quad[9], quad[13]});
        for (int py = static_cast<int>(qy0 * scale); py < static_cast<int>(qy1 * scale); ++py)
            for (int px = static_cast<int>(qx0 * scale); px < static_cast<int>(qx1 * scale); ++px) {
                const int X = x + px, Y = y + py;
                if (X < 0 || Y < 0 || X >= img.width || Y >= img.height) continue;
                std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(Y) * img.width + X) * 3];
                p[0] = r;
                p[1] = g;
                p[2] = b;
            }
    }
}

Image eyeTexture() {
    constexpr int kW = 64, kH = 128;   // 32 columns of longitude per eye
    constexpr double kPupilDeg = 11.0, kIrisDeg = 30.0, kLimbusDeg = 3.0;  // angles from the pupil pole
    Image img(kW, kH);
    for (int y = 0; y < kH; ++y) {
        const double deg = 180.0 * (y + 0.5) / kH;
        for (int x = 0; x < kW; ++x) {
            double r = 0.93, g = 0.92, b = 0.89;  // sclera
            if (deg < kPupilDeg) {
                r = g = b = 0.04;
            } else if (deg < kIrisDeg) {
                // Radial streaks: 12 per eye around the pupil, brighter towards the pupil.
                const double streak = 0.85 + 0.15 * std::cos(2.0 * kPi * 12.0 * (x % (kW / 2)) / (kW / 2.0));
                const double inner = 1.15 - 0.35 * (deg - kPupilDeg) / (kIrisDeg - kPupilDeg);
                const double limbus = deg > kIrisDeg - kLimbusDeg ? 0.45 : 1.0;
                const double k = streak * inner * limbus;
                r = 0.22 * k, g = 0.42 * k, b = 0.55 * k;
            }
            auto* p = &img.rgb[3 * static_cast<std::size_t>(y * kW + x)];
            p[0] = static_cast<std::uint8_t>(std::lround(std::min(1.0, r) * 255.0));
            p[1] = static_cast<std::uint8_t>(std::lround(std::min(1.0, g) * 255.0));
            p[2] = static_cast<std::uint8_t>(std::lround(std::min(1.0, b) * 255.0));
        }
    }
    return img;
}

bool writePng(const std::string& path, const Image& img) {
    return stbi_write_png(path.c_str(), img.width, img.height, 3, img.rgb.data(), img.width * 3) != 0;
}

}  // namespace morphkit::headgen
