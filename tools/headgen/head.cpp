// morphkit-headgen: procedural head. See head.hpp.
//
// Construction:
//  * The skin is an implicit surface (smooth unions of ellipsoids for cranium,
//    face, jaw, chin, neck, brow, cheekbones, nose, lips; smooth subtraction
//    for the eye sockets). It is sampled by casting rays from a fixed origin
//    inside the head on a latitude/longitude grid: rings top to bottom,
//    columns around the Y axis with the texture seam at the back (-Z).
//    Rings and columns are spaced non-uniformly (denser on the face).
//  * One ring passes exactly through the mouth line; between the two mouth
//    corners its vertices are duplicated so the upper and lower lip are
//    separate (a slit that the jaw drop opens).
//  * Eyeballs, ears and a mouth cavity are separate closed shells.
//  * Action units are compact-support displacement fields on skin vertices.
#include "head.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace morphkit::headgen {

double smoothstep(double e0, double e1, double x) {
    const double t = std::min(1.0, std::max(0.0, (x - e0) / (e1 - e0)));
    return t * t * (3.0 - 2.0 * t);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

double smin(double a, double b, double k) {
    const double h = clamp01(0.5 + 0.5 * (b - a) / k);
    return b + (a - b) * h - k * h * (1.0 - h);
}

double smax(double a, double b, double k) { return -smin(-a, -b, k); }

// Approximate signed distance to an axis-aligned ellipsoid centred at 0.
double sdEllipsoid(const Vec3& p, const Vec3& r) {
    const double k0 = glm::length(p / r);
    const double k1 = glm::length(p / (r * r));
    if (k1 < 1e-12) return -std::min(r.x, std::min(r.y, r.z));
    return k0 * (k0 - 1.0) / k1;
}

// Exact distance to a round cone (capsule with different end radii).
double sdRoundCone(const Vec3& p, const Vec3& a, const Vec3& b, double r1, double r2) {
    const Vec3 ba = b - a;
    const double l2 = glm::dot(ba, ba);
    const double rr = r1 - r2;
    const double a2 = l2 - rr * rr;
    const double il2 = 1.0 / l2;
    const Vec3 pa = p - a;
    const double y = glm::dot(pa, ba);
    const double z = y - l2;
    const Vec3 xv = pa * l2 - ba * y;
    const double x2 = glm::dot(xv, xv);
    const double y2 = y * y * l2;
    const double z2 = z * z * l2;
    const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
    const double sz = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0);
    const double sy = y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0);
    if (sz * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
    if (sy * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
    return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

// ---------------------------------------------------------------------------
// Anatomy constants (metres).
constexpr double kMouthY = -0.0615;
const Vec3 kEyeCenter(0.0315, 0.0045, 0.0665);
const Vec3 kEyeRadii(0.0138, 0.0122, 0.0122);
const Vec3 kRayOrigin(0.0, -0.012, -0.016);
const Vec3 kJawHinge(0.0, -0.004, -0.012);

double headSdf(const Vec3& p) {
    const Vec3 s(std::abs(p.x), p.y, p.z);  // mirrored for symmetric features
    // Cranium and face masses.
    double d = sdEllipsoid(p - Vec3(0.0, 0.026, -0.012), Vec3(0.0745, 0.087, 0.095));
    d = smin(d, sdEllipsoid(p - Vec3(0.0, -0.018, 0.026), Vec3(0.064, 0.064, 0.066)), 0.02);
    {  // jaw, narrowing towards the chin
        const double taper = 1.0 - 0.36 * clamp01((p.z + 0.01) / 0.10);
        Vec3 q = p - Vec3(0.0, -0.066, 0.012);
        q.x /= taper;
        d = smin(d, sdEllipsoid(q, Vec3(0.058, 0.039, 0.078)) * taper, 0.02);
    }
    d = smin(d, sdEllipsoid(p - Vec3(0.0, -0.093, 0.071), Vec3(0.021, 0.015, 0.02)), 0.012);
    {  // neck: elliptic cylinder, capped inside the head
        const Vec2 q(p.x / 0.058, (p.z + 0.024) / 0.061);
        double dn = (glm::length(q) - 1.0) * 0.06;
        dn = std::max(dn, p.y + 0.03);
        dn = std::max(dn, -0.34 - p.y);
        d = smin(d, dn, 0.025);
    }
    {  // brow ridge
        const Vec3 r(0.03, 0.012, 0.02);
        const double bl = sdEllipsoid(p - Vec3(0.029, 0.023, 0.064), r);
        const double br = sdEllipsoid(p - Vec3(-0.029, 0.023, 0.064), r);
        d = smin(d, smin(bl, br, 0.01), 0.014);
    }
    // Cheekbones.
    d = smin(d, sdEllipsoid(s - Vec3(0.046, -0.014, 0.052), Vec3(0.02, 0.015, 0.022)), 0.015);
    d = smin(d, sdEllipsoid(s - Vec3(0.040, -0.046, 0.05), Vec3(0.019, 0.021, 0.021)), 0.02);
    {  // nose: bridge, tip, wings
        double nose = sdRoundCone(p, Vec3(0.0, 0.006, 0.079), Vec3(0.0, -0.027, 0.104), 0.0055,
                                  0.0075);
        nose = smin(nose, sdEllipsoid(p - Vec3(0.0, -0.031, 0.105), Vec3(0.0095, 0.0085, 0.0095)),
                    0.004);
        nose = smin(nose,
                    sdEllipsoid(s - Vec3(0.0125, -0.037, 0.089), Vec3(0.0075, 0.0065, 0.0075)),
                    0.005);
        d = smin(d, nose, 0.006);
    }
    {  // lips
        const double upper =
            sdEllipsoid(p - Vec3(0.0, -0.0563, 0.085), Vec3(0.021, 0.0058, 0.0092));
        const double lower =
            sdEllipsoid(p - Vec3(0.0, -0.0670, 0.083), Vec3(0.019, 0.0066, 0.0092));
        d = smin(d, smin(upper, lower, 0.004), 0.008);
        // groove along the mouth line
        d = smax(d, -sdEllipsoid(p - Vec3(0.0, kMouthY, 0.097), Vec3(0.024, 0.0022, 0.0065)),
                 0.0015);
    }
    // Eye sockets (the eyeballs poke through the carved skin).
    d = smax(d, -sdEllipsoid(s - Vec3(0.0315, 0.0040, 0.092), Vec3(0.0195, 0.0079, 0.02)), 0.003);
    return d;
}

Vec3 rayDir(double elev, double azim) {
    return Vec3(std::cos(elev) * std::sin(azim), std::sin(elev), std::cos(elev) * std::cos(azim));
}

// Outermost intersection of the ray o + t*dir with the skin.
Vec3 castRay(const Vec3& o, const Vec3& dir) {
    double t = 0.45;
    double v = headSdf(o + t * dir);
    while (t > 0.0) {
        const double step = std::max(0.0008, 0.5 * v);
        const double tn = std::max(0.0, t - step);
        const double vn = headSdf(o + tn * dir);
        if (vn <= 0.0) {
            double lo = tn, hi = t;  // lo inside, hi outside
            for (int i = 0; i < 48; ++i) {
                const double mid = 0.5 * (lo + hi);
                if (headSdf(o + mid * dir) <= 0.0) lo = mid; else hi = mid;
            }
            return o + 0.5 * (lo + hi) * dir;
        }
        t = tn;
        v = vn;
    }
    return o;
}

Vec3 skinPoint(double elev, double azim) { return castRay(kRayOrigin, rayDir(elev, azim)); }

// Inverse of a monotone table (xs increasing, ys increasing).
double invertTable(const std::vector<double>& xs, const std::vector<double>& ys, double y) {
    if (y <= ys.front()) return xs.front();
    if (y >= ys.back()) return xs.back();
    const auto it = std::lower_bound(ys.begin(), ys.end(), y);
    const std::size_t i = static_cast<std::size_t>(it - ys.begin());
    const double t = (y - ys[i - 1]) / std::max(1e-300, ys[i] - ys[i - 1]);
    return xs[i - 1] + t * (xs[i] - xs[i - 1]);
}

// Row density along the front profile (relative).
double rowDensity(const Vec3& p) {
    double w = 0.45;  // top and back of the head
    const double face = smoothstep(0.02, 0.05, p.z) * smoothstep(-0.125, -0.105, p.y) *
                        (1.0 - smoothstep(0.035, 0.06, p.y));
    w += 1.4 * face;
    w += 1.9 * std::exp(-std::pow((p.y - 0.006) / 0.011, 2.0)) * face;  // eyes
    w += 1.7 * std::exp(-std::pow((p.y - kMouthY) / 0.011, 2.0)) * face;  // lips
    w += 0.8 * std::exp(-std::pow((p.y + 0.040) / 0.007, 2.0)) * face;  // nose base
    if (p.y < -0.12) w = std::min(w, 0.35);  // neck
    return w;
}

double columnDensity(double azim) { return 0.55 + 2.1 * std::exp(-std::pow(azim / 0.72, 2.0)); }

constexpr int kRings = 54;    // rings below the crown pole
constexpr int kColumns = 96;   // around the head (even)
constexpr double kElevMin = -1.33;

struct Grid {
    std::vector<double> ringElev;  // size kRings + 1, [0] = pole
    std::vector<double> colAzim;   // size kColumns
    std::vector<double> colShift;  // per-column elevation correction at the mouth ring
    int mouthRing = 0;
};

Grid makeGrid() {
    Grid g;
    // Rows: weighted arc length along the front profile.
    const int kSamples = 1600;
    std::vector<double> elev(kSamples + 1), arc(kSamples + 1);
    Vec3 prev{};
    for (int k = 0; k <= kSamples; ++k) {
        elev[k] = 0.5 * kPi - (0.5 * kPi - kElevMin) * k / kSamples;
        const Vec3 p = skinPoint(elev[k], 0.0);
        arc[k] = k == 0 ? 0.0 : arc[k - 1] + glm::length(p - prev) * rowDensity(0.5 * (p + prev));
        prev = p;
    }
    // Elevation of the mouth line at the front (bisection on the height).
    double eHi = -0.05, eLo = -0.8;  // y(eHi) > mouth > y(eLo)
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (eHi + eLo);
        if (skinPoint(mid, 0.0).y > kMouthY) eHi = mid; else eLo = mid;
    }
    const double eMouth = 0.5 * (eHi + eLo);
    // arc as a function of decreasing elevation: build an increasing table.
    std::vector<double> negElev(elev.size());
    for (std::size_t k = 0; k < elev.size(); ++k) negElev[k] = -elev[k];
    double sM = 0.0;  // arc length at the mouth
    {
        const auto it = std::lower_bound(negElev.begin(), negElev.end(), -eMouth);
        const std::size_t i = static_cast<std::size_t>(it - negElev.begin());
        const double t = (-eMouth - negElev[i - 1]) / (negElev[i] - negElev[i - 1]);
        sM = arc[i - 1] + t * (arc[i] - arc[i - 1]);
    }
    const double sTotal = arc.back();
    const int nAbove = static_cast<int>(std::lround(kRings * sM / sTotal));
    g.mouthRing = nAbove;
    g.ringElev.resize(kRings + 1);
    for (int i = 0; i <= kRings; ++i) {
        double s;
        if (i <= nAbove) s = sM * i / nAbove;
        else s = sM + (sTotal - sM) * (i - nAbove) / (kRings - nAbove);
        g.ringElev[i] = i == nAbove ? eMouth : -invertTable(negElev, arc, s);
    }
    g.ringElev[0] = 0.5 * kPi;

    // Columns: inverse CDF of the column density, seam at the back.
    const int kCSamples = 4000;
    std::vector<double> az(kCSamples + 1), cdf(kCSamples + 1);
    for (int k = 0; k <= kCSamples; ++k) {
        az[k] = -kPi + 2.0 * kPi * k / kCSamples;
        cdf[k] = k == 0 ? 0.0
                        : cdf[k - 1] + (az[k] - az[k - 1]) *
                                           columnDensity(0.5 * (az[k] + az[k - 1]));
    }
    g.colAzim.resize(kColumns);
    for (int j = 0; j < kColumns; ++j) {
        const double u = static_cast<double>(j) / kColumns;
        g.colAzim[j] = invertTable(az, cdf, u * cdf.back());
    }
    g.colAzim[kColumns / 2] = 0.0;
    for (int j = 1; j < kColumns / 2; ++j) g.colAzim[kColumns - j] = -g.colAzim[j];  // exact symmetry
    g.colAzim[0] = -kPi;

    // Mouth ring: per-column elevation correction so that it stays at kMouthY.
    g.colShift.assign(kColumns, 0.0);
    for (int j = 0; j < kColumns; ++j) {
        const double a = g.colAzim[j];
        const double fade = 1.0 - smoothstep(0.55, 1.0, std::abs(a));
        if (fade <= 0.0) continue;
        if (j > kColumns / 2) {  // mirror
            g.colShift[j] = g.colShift[kColumns - j];
            continue;
        }
        double hi = eMouth + 0.15, lo = eMouth - 0.15;
        for (int i = 0; i < 50; ++i) {
            const double mid = 0.5 * (hi + lo);
            if (skinPoint(mid, a).y > kMouthY) hi = mid; else lo = mid;
        }
        g.colShift[j] = (0.5 * (hi + lo) - eMouth) * fade;
    }
    for (int j = kColumns / 2 + 1; j < kColumns; ++j) g.colShift[j] = g.colShift[kColumns - j];
    return g;
}

// Appends a closed UV-sphere shell with poles along local +Z.
// `xf` maps a point of the unit sphere (and its spherical angles) to world.
template <class Xf>
void addSphereShell(HeadMesh& m, int nLat, int nLon, Part part, Material mat, Vec2 uv0, Vec2 uv1,
                    const Vec3& center, Xf xf) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const auto tbase = static_cast<std::uint32_t>(m.texcoords.size());
    const auto faceBegin = m.faces.size();
    auto push = [&](const Vec3& p) {
        m.positions.push_back(p);
        m.part.push_back(part);
        m.lipSide.push_back(LipSide::None);
    };
    push(xf(Vec3(0, 0, 1), 0.0, 0.0));
    for (int i = 1; i < nLat; ++i) {
        const double th = kPi * i / nLat;
        for (int j = 0; j < nLon; ++j) {
            const double ph = 2.0 * kPi * j / nLon;
            push(xf(Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)),
                    th, ph));
        }
    }
    push(xf(Vec3(0, 0, -1), kPi, 0.0));
    // texcoords: (nLat+1) rows x (nLon+1) columns (seam duplicated, poles per column)
    for (int i = 0; i <= nLat; ++i)
        for (int j = 0; j <= nLon; ++j)
            m.texcoords.push_back(uv0 + (uv1 - uv0) * Vec2(static_cast<double>(j) / nLon,
                                                           1.0 - static_cast<double>(i) / nLat));
    auto pid = [&](int i, int j) -> std::uint32_t {
        if (i == 0) return base;
        if (i == nLat) return base + 1 + static_cast<std::uint32_t>((nLat - 1) * nLon);
        return base + 1 + static_cast<std::uint32_t>((i - 1) * nLon + (j % nLon));
    };
    auto tid = [&](int i, int j) { return tbase + static_cast<std::uint32_t>(i * (nLon + 1) + j); };
    for (int i = 0; i < nLat; ++i) {
        for (int j = 0; j < nLon; ++j) {
            Face f;
            f.material = mat;
            if (i == 0) {
                f.count = 3;
                f.c[0] = {pid(0, j), tid(0, j)};
                f.c[1] = {pid(1, j), tid(1, j)};
                f.c[2] = {pid(1, j + 1), tid(1, j + 1)};
            } else if (i == nLat - 1) {
                f.count = 3;
                f.c[0] = {pid(i, j), tid(i, j)};
                f.c[1] = {pid(nLat, j), tid(nLat, j)};
                f.c[2] = {pid(i, j + 1), tid(i, j + 1)};
            } else {
                f.c[0] = {pid(i, j), tid(i, j)};
                f.c[1] = {pid(i + 1, j), tid(i + 1, j)};
                f.c[2] = {pid(i + 1, j + 1), tid(i + 1, j + 1)};
                f.c[3] = {pid(i, j + 1), tid(i, j + 1)};
            }
            m.faces.push_back(f);
        }
    }
    // Make the winding face outwards (majority vote against the shell centre).
    double vote = 0.0;
    for (std::size_t k = faceBegin; k < m.faces.size(); ++k) {
        const Face& f = m.faces[k];
        const Vec3 a = m.positions[f.c[0].p], b = m.positions[f.c[1].p],
                   c = m.positions[f.c[2].p];
        vote += glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0 - center);
    }
    if (vote < 0.0) {
        for (std::size_t k = faceBegin; k < m.faces.size(); ++k) {
            Face& f = m.faces[k];
            std::reverse(f.c.begin(), f.c.begin() + f.count);
        }
    }
}

}  // namespace

// ---------------------------------------------------------------------------

HeadMesh generateHead() {
    HeadMesh m;
    m.materials = {"skin", "lips", "eyes", "mouth", "teeth"};
    m.materialColors = {Vec3(0.80, 0.60, 0.50), Vec3(0.72, 0.44, 0.42), Vec3(1.00, 1.00, 1.00),
                        Vec3(0.30, 0.08, 0.08), Vec3(0.90, 0.88, 0.80)};

    const Grid g = makeGrid();
    const int R = kRings, C = kColumns;

    // Skin grid positions: pole, then rings 1..R with C vertices each.
    auto pushV = [&](const Vec3& p, Part part, LipSide side) {
        m.positions.push_back(p);
        m.part.push_back(part);
        m.lipSide.push_back(side);
    };
    pushV(skinPoint(0.5 * kPi, 0.0), Part::Skin, LipSide::None);
    for (int i = 1; i <= R; ++i) {
        const int k = std::abs(i - g.mouthRing);
        const double infl = k >= 6 ? 0.0 : 0.5 * (1.0 + std::cos(kPi * k / 6.0));
        for (int j = 0; j < C; ++j) {
            const double e = g.ringElev[i] + infl * g.colShift[j];
            pushV(skinPoint(e, g.colAzim[j]), Part::Skin, LipSide::None);
        }
    }
    auto gid = [&](int i, int j) -> std::uint32_t {
        if (i == 0) return 0;
        return 1 + static_cast<std::uint32_t>((i - 1) * C + ((j % C + C) % C));
    };
    // Texcoords: (R+1) rows x (C+1) columns (u = 1 duplicates the back seam).
    // Skin atlas uses v in [0.25, 1]; ears use v in [0, 0.25].
    for (int i = 0; i <= R; ++i)
        for (int j = 0; j <= C; ++j)
            m.texcoords.emplace_back(
                i == 0 ? (j + 0.5) / C : static_cast<double>(j) / C,
                1.0 - 0.75 * static_cast<double>(i) / R);
    auto tid = [&](int i, int j) { return static_cast<std::uint32_t>(i * (C + 1) + j); };

    // Mouth slit: corners are the first columns (going outwards from the
    // front) whose |x| reaches the corner width.
    const int front = C / 2;
    int jr = front + 1;
    while (jr < C - 1 && m.positions[gid(g.mouthRing, jr)].x < 0.0235) ++jr;
    const int jl = C - jr;  // mirror column
    std::vector<std::uint32_t> lowerCopy(C, 0);
    for (int j = jl + 1; j <= jr - 1; ++j) {
        const std::uint32_t up = gid(g.mouthRing, j);
        m.lipSide[up] = LipSide::Upper;
        lowerCopy[j] = static_cast<std::uint32_t>(m.positions.size());
        pushV(m.positions[up], Part::Skin, LipSide::Lower);
    }
    Landmarks& lm = m.landmarks;
    lm.mouthY = kMouthY;
    lm.mouthCornerX = m.positions[gid(g.mouthRing, jr)].x;
    lm.mouthCornerZ = m.positions[gid(g.mouthRing, jr)].z;
    lm.eyeCenter = kEyeCenter;
    lm.eyeRadii = kEyeRadii;
    lm.jawHinge = kJawHinge;

    // Skin faces (winding: outward normals).
    std::vector<Face> skinFaces;
    for (int j = 0; j < C; ++j) {  // crown fan
        Face f;
        f.count = 3;
        f.c[0] = {gid(0, 0), tid(0, j)};
        f.c[1] = {gid(1, j), tid(1, j)};
        f.c[2] = {gid(1, j + 1), tid(1, j + 1)};
        skinFaces.push_back(f);
    }
    for (int i = 1; i < R; ++i) {
        for (int j = 0; j < C; ++j) {
            Face f;
            f.c[0] = {gid(i, j), tid(i, j)};
            f.c[1] = {gid(i + 1, j), tid(i + 1, j)};
            f.c[2] = {gid(i + 1, j + 1), tid(i + 1, j + 1)};
            f.c[3] = {gid(i, j + 1), tid(i, j + 1)};
            if (i == g.mouthRing) {  // faces below the slit use the lower-lip copies
                if (j >= jl + 1 && j <= jr - 1) f.c[0].p = lowerCopy[j];
                if (j + 1 >= jl + 1 && j + 1 <= jr - 1) f.c[3].p = lowerCopy[j + 1];
            }
            skinFaces.push_back(f);
        }
    }
    // Orientation check for the grid.
    {
        double vote = 0.0;
        for (const Face& f : skinFaces) {
            const Vec3 a = m.positions[f.c[0].p], b = m.positions[f.c[1].p],
                       c = m.positions[f.c[2].p];
            vote += glm::dot(glm::cross(b - a, c - a), a - kRayOrigin);
        }
        if (vote < 0.0)
            for (Face& f : skinFaces) std::reverse(f.c.begin(), f.c.begin() + f.count);
    }
    // Lips material: bands of whole face rows above (2) and below (3) the
    // slit, tapering to one row at the corners (no staircase edges).
    for (std::size_t fi = 0; fi < skinFaces.size(); ++fi) {
        Face& f = skinFaces[fi];
        f.material = kSkin;
        if (fi < static_cast<std::size_t>(C)) continue;  // crown fan
        const int i = 1 + static_cast<int>((fi - C) / C);  // face between rings i and i+1
        Vec3 c(0.0);
        for (int k = 0; k < f.count; ++k) c += m.positions[f.c[k].p];
        c /= static_cast<double>(f.count);
        if (c.z < 0.06) continue;
        const double ax = std::abs(c.x), xc = lm.mouthCornerX;
        const int rel = i - g.mouthRing;  // -1, -2: upper lip; 0, 1, 2: lower lip
        bool lip = false;
        if (rel == -1) lip = ax < xc;
        if (rel == -2) lip = ax < xc - 0.0045;
        if (rel == 0) lip = ax < xc;
        if (rel == 1) lip = ax < xc - 0.002;
        if (rel == 2) lip = ax < xc - 0.0045;
        if (lip) f.material = kLips;
    }
    m.faces = std::move(skinFaces);

    // Ears: flattened, cupped ellipsoids standing off the side of the head.
    for (int side = 0; side < 2; ++side) {
        const double sx = side == 0 ? 1.0 : -1.0;
        const Vec3 center(sx * 0.0735, -0.006, -0.016);
        const double tilt = 0.26, flare = 0.38;
        auto xf = [&](const Vec3& u, double, double) {
            // local frame: X thickness (outwards), Y up, Z forward; the
            // sphere's pole axis (u.z) is mapped onto the thickness axis.
            const double hy = 0.031, hz = 0.0175, hx = 0.0065;
            double ly = u.y * hy;
            double lz = u.x * hz;
            double lx = u.z * hx;
            // narrower lobe at the bottom, wider top
            const double wz = 0.72 + 0.28 * smoothstep(-0.03, 0.01, ly);
            lz *= wz;
            // cupped outer side (concha) leaving a rim (helix)
            const double rho = std::sqrt(u.x * u.x + u.y * u.y);
            if (u.z > 0.0) lx -= 0.0085 * std::pow(clamp01(1.0 - std::pow(rho / 0.78, 2.0)), 2.0);
            lx += 0.002 * (1.0 - std::pow(u.y, 2.0));  // slight bulge
            // tilt the top backwards, flare the back edge outwards
            const double y1 = ly * std::cos(tilt) + lz * std::sin(tilt);
            const double z1 = -ly * std::sin(tilt) + lz * std::cos(tilt);
            const double x2 = lx * std::cos(flare) - z1 * std::sin(flare);
            const double z2 = lx * std::sin(flare) + z1 * std::cos(flare);
            return center + Vec3(sx * x2, y1, z2);
        };
        const Vec2 uv0(side == 0 ? 0.0 : 0.5, 0.0), uv1(side == 0 ? 0.5 : 1.0, 0.25);
        addSphereShell(m, 11, 12, Part::Ear, kSkin, uv0, uv1, center, xf);
    }

    // Eyeballs (pole = pupil, looking down +Z).
    for (int side = 0; side < 2; ++side) {
        const double sx = side == 0 ? 1.0 : -1.0;
        const Vec3 center(sx * kEyeCenter.x, kEyeCenter.y, kEyeCenter.z);
        auto xf = [&](const Vec3& u, double, double) { return center + u * kEyeRadii; };
        const Vec2 uv0(side == 0 ? 0.0 : 0.5, 0.0), uv1(side == 0 ? 0.5 : 1.0, 1.0);
        addSphereShell(m, 10, 14, side == 0 ? Part::EyeRight : Part::EyeLeft, kEyes, uv0, uv1,
                       center, xf);
    }

    // Mouth cavity behind the lips (seen when the jaw opens).
    {
        const Vec3 center(0.0, kMouthY - 0.004, 0.063);
        const Vec3 r(0.022, 0.016, 0.016);
        auto xf = [&](const Vec3& u, double, double) { return center + u * r; };
        addSphereShell(m, 8, 12, Part::MouthInterior, kMouth, Vec2(0.0), Vec2(1.0), center, xf);
    }
    // Teeth: flattened shells bent along the dental arch, just behind the lips.
    for (int k = 0; k < 2; ++k) {
        const Vec3 center(0.0, kMouthY + (k == 0 ? 0.0022 : -0.0058), 0.0815);
        const Vec3 r(0.0165, k == 0 ? 0.0046 : 0.0040, 0.0042);
        auto xf = [&](const Vec3& u, double, double) {
            Vec3 q = center + Vec3(u.x, u.y, u.z) * r;
            q.z -= 14.0 * q.x * q.x;
            return q;
        };
        addSphereShell(m, 6, 12, k == 0 ? Part::TeethUpper : Part::TeethLower, kTeeth,
                       Vec2(0.5 * k, 0.0), Vec2(0.5 * k + 0.5, 1.0), center, xf);
    }

    std::stable_sort(m.faces.begin(), m.faces.end(),
                     [](const Face& a, const Face& b) { return a.material < b.material; });
    return m;
}

// ---------------------------------------------------------------------------
// Action units

const std::vector<ActionUnitInfo>& actionUnits() {
    static const std::vector<ActionUnitInfo> kUnits = {
        {ActionUnit::AU01, 1, "AU01_inner_brow_raise", "Inner brow raiser"},
        {ActionUnit::AU02, 2, "AU02_outer_brow_raise", "Outer brow raiser"},
        {ActionUnit::AU04, 4, "AU04_brow_lower", "Brow lowerer"},
        {ActionUnit::AU05, 5, "AU05_upper_lid_raise", "Upper lid raiser"},
        {ActionUnit::AU06, 6, "AU06_cheek_raise", "Cheek raiser"},
        {ActionUnit::AU07, 7, "AU07_lid_tighten", "Lid tightener"},
        {ActionUnit::AU09, 9, "AU09_nose_wrinkle", "Nose wrinkler"},
        {ActionUnit::AU12, 12, "AU12_lip_corner_pull", "Lip corner puller"},
        {ActionUnit::AU15, 15, "AU15_lip_corner_depress", "Lip corner depressor"},
        {ActionUnit::AU20, 20, "AU20_lip_stretch", "Lip stretcher"},
        {ActionUnit::AU23, 23, "AU23_lip_tighten", "Lip tightener"},
        {ActionUnit::AU26, 26, "AU26_jaw_drop", "Jaw drop"},
    };
    return kUnits;
}

const ActionUnitInfo& actionUnitInfo(ActionUnit au) {
    for (const auto& u : actionUnits())
        if (u.id == au) return u;
    return actionUnits().front();
}

const std::vector<Expression>& expressions() {
    using A = ActionUnit;
    static const std::vector<Expression> kExpr = {
        {"anger", {A::AU04, A::AU05, A::AU07, A::AU23}},
        {"disgust", {A::AU09, A::AU15}},
        {"fear", {A::AU01, A::AU02, A::AU04, A::AU05, A::AU20, A::AU26}},
        {"happiness", {A::AU06, A::AU12}},
        {"sadness", {A::AU01, A::AU04, A::AU15}},
        {"surprise", {A::AU01, A::AU02, A::AU05, A::AU26}},
    };
    return kExpr;
}

double bump(const Vec3& p, const Vec3& c, const Vec3& r) {
    const Vec3 q = (p - c) / r;
    const double d2 = glm::dot(q, q);
    if (d2 >= 1.0) return 0.0;
    const double t = 1.0 - d2;
    return t * t;
}

namespace {

// Adds a mirrored pair of bumps: `c` and `disp` are given for the +x side.
void addPair(std::vector<Vec3>& d, const HeadMesh& m, const Vec3& c, const Vec3& r,
             const Vec3& disp) {
    const Vec3 cl(-c.x, c.y, c.z), dl(-disp.x, disp.y, disp.z);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        if (m.part[i] != Part::Skin) continue;
        const Vec3& p = m.positions[i];
        const double wr = bump(p, c, r), wl = bump(p, cl, r);
        if (wr > 0.0) d[i] += wr * disp;
        if (wl > 0.0) d[i] += wl * dl;
    }
}

}  // namespace

// The jaw's share of a vertex: 1 on the lower teeth, on the skin 1 below the mouth slit in front of
// the hinge fading to 0 towards the corners' level, the neck and the cheeks near the ears; the
// lower lip near the corners lags behind (an oval opening). 0 elsewhere.
double jawShare(const HeadMesh& m, std::size_t i) {
    const Landmarks& lm = m.landmarks;
    if (m.part[i] == Part::TeethLower) return 1.0;
    if (m.part[i] != Part::Skin) return 0.0;
    const Vec3& p = m.positions[i];
    const Vec3 h = lm.jawHinge;
    const double xc = lm.mouthCornerX, ym = lm.mouthY;
    const double ax = std::abs(p.x);
    double psi;
    if (m.lipSide[i] == LipSide::Upper) psi = kPi;
    else if (m.lipSide[i] == LipSide::Lower) psi = -kPi;
    else psi = std::atan2(p.y - lm.mouthY, std::abs(p.x) - lm.mouthCornerX);
    const double a = 1.0 - smoothstep(-0.55, 0.4, psi);
    const double b = smoothstep(h.z, h.z + 0.035, p.z);
    const double c = smoothstep(-0.142, -0.116, p.y);
    const double side = 1.0 - smoothstep(0.045, 0.064, ax);  // cheeks near the ears stay
    // lower lip near the corners lags behind the jaw (oval opening)
    const double q = std::min(1.0, (ax / xc) * (ax / xc));
    const double band = m.lipSide[i] == LipSide::Lower ? 1.0 : smoothstep(ym - 0.012, ym - 0.001, p.y);
    const double lat = 1.0 - smoothstep(xc, xc + 0.012, ax);
    const double lag = 1.0 - 0.6 * q * band * lat;
    return a * b * c * side * lag;
}

std::vector<Vec3> jawDrop(const HeadMesh& m, double angle, double lift) {
    std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
    const Landmarks& lm = m.landmarks;
    const Vec3 h = lm.jawHinge;
    const double xc = lm.mouthCornerX, ym = lm.mouthY;
    auto rotated = [&](const Vec3& p, double ang) {  // about the hinge axis (X), radians
        const Vec3 v = p - h;
        return h + Vec3(v.x, v.y * std::cos(ang) - v.z * std::sin(ang), v.z * std::cos(ang) + v.y * std::sin(ang));
    };
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const Vec3& p = m.positions[i];
        if (m.part[i] == Part::TeethLower) {  // rigid with the jaw
            d[i] = rotated(p, angle) - p;
            continue;
        }
        if (m.part[i] != Part::Skin) continue;
        const double ax = std::abs(p.x);
        // upper lip: centre lifts a little (oval opening)
        if (m.lipSide[i] != LipSide::Lower && p.y >= ym && ax < xc)
            d[i].y += lift * (1.0 - (ax / xc) * (ax / xc)) * bump(p, Vec3(0.0, ym, 0.09), Vec3(xc, 0.01, 0.025));
        const double w = jawShare(m, i);
        if (w > 0.0) d[i] = rotated(p, angle * w) - p;
    }
    return d;
}

std::vector<Vec3> actionUnitDisplacement(const HeadMesh& m, ActionUnit au) {
    std::vector<Vec3> d(m.positions.size(), Vec3(0.0));
    const Landmarks& lm = m.landmarks;
    const Vec3 corner(lm.mouthCornerX, lm.mouthY, lm.mouthCornerZ);
    const Vec3 eye = lm.eyeCenter;
    switch (au) {
        case ActionUnit::AU01:  // inner brow raiser
            addPair(d, m, Vec3(0.012, 0.026, 0.088), Vec3(0.02, 0.022, 0.03),
                    Vec3(0.0, 0.0070, 0.0008));
            break;
        case ActionUnit::AU02:  // outer brow raiser
            addPair(d, m, Vec3(0.046, 0.024, 0.078), Vec3(0.022, 0.02, 0.032),
                    Vec3(0.0005, 0.0065, 0.0));
            break;
        case ActionUnit::AU04:  // brow lowerer: down and together
            addPair(d, m, Vec3(0.020, 0.021, 0.088), Vec3(0.024, 0.018, 0.03),
                    Vec3(-0.0035, -0.0040, 0.0010));
            break;
        case ActionUnit::AU05:  // upper lid raiser: lid margin up and behind the eyeball
            addPair(d, m, Vec3(eye.x, eye.y + 0.0065, 0.08), Vec3(0.019, 0.0075, 0.02),
                    Vec3(0.0, 0.0022, -0.0030));
            break;
        case ActionUnit::AU06:  // cheek raiser
            addPair(d, m, Vec3(0.037, -0.017, 0.07), Vec3(0.026, 0.024, 0.03),
                    Vec3(0.0008, 0.0042, 0.0018));
            break;
        case ActionUnit::AU07:  // lid tightener: lower lid up, upper lid slightly down
            addPair(d, m, Vec3(eye.x, eye.y - 0.0075, 0.078), Vec3(0.018, 0.0075, 0.02),
                    Vec3(0.0, 0.0024, 0.0008));
            addPair(d, m, Vec3(eye.x, eye.y + 0.0065, 0.08), Vec3(0.018, 0.007, 0.02),
                    Vec3(0.0, -0.0010, 0.0));
            break;
        case ActionUnit::AU09:  // nose wrinkler: nose root and wings up
            addPair(d, m, Vec3(0.004, 0.0, 0.09), Vec3(0.02, 0.02, 0.03),
                    Vec3(0.0, 0.0028, -0.0010));
            addPair(d, m, Vec3(0.013, -0.034, 0.09), Vec3(0.013, 0.013, 0.02),
                    Vec3(0.0006, 0.0035, 0.0));
            addPair(d, m, Vec3(0.012, 0.018, 0.088), Vec3(0.014, 0.012, 0.03),
                    Vec3(-0.0008, -0.0020, 0.0));  // procerus pulls the inner brows down
            for (std::size_t i = 0; i < m.positions.size(); ++i) {  // upper lip lifts
                if (m.part[i] != Part::Skin || m.lipSide[i] == LipSide::Lower) continue;
                const Vec3& p = m.positions[i];
                if (p.y < lm.mouthY) continue;
                const double w = bump(p, Vec3(0.0, lm.mouthY + 0.006, 0.09), Vec3(0.02, 0.011, 0.025));
                if (w > 0.0) d[i].y += 0.0018 * w;
            }
            break;
        case ActionUnit::AU12:  // lip corner puller: up, out, back
            addPair(d, m, corner, Vec3(0.022, 0.020, 0.03), Vec3(0.0042, 0.0058, -0.0024));
            break;
        case ActionUnit::AU15:  // lip corner depressor
            addPair(d, m, corner + Vec3(0.0, -0.003, 0.0), Vec3(0.02, 0.02, 0.03),
                    Vec3(0.0008, -0.0058, 0.0));
            break;
        case ActionUnit::AU20:  // lip stretcher: corners sideways
            addPair(d, m, corner, Vec3(0.024, 0.018, 0.03), Vec3(0.0056, -0.0012, -0.0018));
            break;
        case ActionUnit::AU23: {  // lip tightener: lips pressed thin and narrowed
            const Vec3 c(0.0, lm.mouthY, 0.09), r(0.032, 0.017, 0.03);
            for (std::size_t i = 0; i < m.positions.size(); ++i) {
                if (m.part[i] != Part::Skin) continue;
                const Vec3& p = m.positions[i];
                const double w = bump(p, c, r);
                if (w <= 0.0) continue;
                d[i] += w * Vec3(-0.08 * p.x, -0.30 * (p.y - lm.mouthY), -0.0016);
            }
            break;
        }
        case ActionUnit::AU26:  // jaw drop: rotate about the hinge axis
            d = jawDrop(m, 0.16, 0.0016);
            break;
    }
    return d;
}

std::vector<Vec3> actionUnitPositions(const HeadMesh& m, ActionUnit au) {
    std::vector<Vec3> p = m.positions;
    const auto d = actionUnitDisplacement(m, au);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += d[i];
    return p;
}

std::vector<Vec3> expressionPositions(const HeadMesh& m, const Expression& e) {
    std::vector<Vec3> p = m.positions;
    for (ActionUnit au : e.units) {
        const auto d = actionUnitDisplacement(m, au);
        for (std::size_t i = 0; i < p.size(); ++i) p[i] += d[i];
    }
    return p;
}

std::vector<Vec3> computeNormals(const HeadMesh& m, const std::vector<Vec3>& pos) {
    std::vector<Vec3> n(pos.size(), Vec3(0.0));
    for (const Face& f : m.faces) {
        Vec3 fn;
        if (f.count == 4)
            fn = glm::cross(pos[f.c[2].p] - pos[f.c[0].p], pos[f.c[3].p] - pos[f.c[1].p]);
        else
            fn = glm::cross(pos[f.c[1].p] - pos[f.c[0].p], pos[f.c[2].p] - pos[f.c[0].p]);
        for (int k = 0; k < f.count; ++k) n[f.c[k].p] += fn;
    }
    for (Vec3& v : n) {
        const double l = glm::length(v);
        v = l > 1e-20 ? v / l : Vec3(0.0, 1.0, 0.0);
    }
    return n;
}

namespace {
void appendFixed(std::string& out, double v, const char* fmt) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    // avoid "-0.00000"
    bool allZero = true;
    for (const char* c = buf; *c; ++c)
        if (*c != '-' && *c != '0' && *c != '.') allZero = false;
    out += (allZero && buf[0] == '-') ? buf + 1 : buf;
}
}  // namespace

namespace {

// One `v` / `vn` line with fixed precision, so the text is the same on every run.
void appendVec3(std::string& out, const char* tag, const Vec3& v, const char* format) {
    out += tag;
    appendFixed(out, v.x, format);
    out += ' ';
    appendFixed(out, v.y, format);
    out += ' ';
    appendFixed(out, v.z, format);
    out += '\n';
}

}  // namespace

std::string toObj(const HeadMesh& m, const std::vector<Vec3>& pos, const std::string& mtlFileName) {
    std::string out;
    out.reserve(pos.size() * 140);
    out += "# morphkit-headgen: generic human head (metres, +Y up, facing +Z)\n";
    out += "mtllib " + mtlFileName + "\n";
    out += "o head\n";
    for (const Vec3& p : pos) appendVec3(out, "v ", p, "%.5f");  // 0.01 mm
    for (const Vec2& t : m.texcoords) {
        out += "vt ";
        appendFixed(out, t.x, "%.4f");
        out += ' ';
        appendFixed(out, t.y, "%.4f");
        out += '\n';
    }
    for (const Vec3& n : computeNormals(m, pos)) appendVec3(out, "vn ", n, "%.4f");
    int current = -1;
    char buf[64];
    for (const Face& f : m.faces) {
        if (f.material != current) {
            current = f.material;
            out += "usemtl " + m.materials[f.material] + "\n";
        }
        out += 'f';
        for (int k = 0; k < f.count; ++k) {
            std::snprintf(buf, sizeof buf, " %u/%u/%u", f.c[k].p + 1, f.c[k].t + 1, f.c[k].p + 1);
            out += buf;
        }
        out += '\n';
    }
    return out;
}

std::string toMtl(const HeadMesh& m) {
    std::string out = "# morphkit-headgen materials\n";
    char buf[128];
    for (std::size_t i = 0; i < m.materials.size(); ++i) {
        const Vec3 c = m.materialColors[i];
        out += "\nnewmtl " + m.materials[i] + "\n";
        std::snprintf(buf, sizeof buf, "Kd %.3f %.3f %.3f\n", c.x, c.y, c.z);
        out += buf;
        out += "Ka 0.000 0.000 0.000\n";
        out += i == kEyes || i == kLips ? "Ks 0.300 0.300 0.300\nNs 60\n"
                                        : "Ks 0.050 0.050 0.050\nNs 10\n";
        out += "d 1\nillum 2\n";
        if (i == kEyes) out += std::string("map_Kd ") + kEyeTextureFile + "\n";
    }
    return out;
}

DisplacementStats displacementStats(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    DisplacementStats s;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const double l = glm::length(b[i] - a[i]);
        if (l > 0.0) ++s.moved;
        s.maxLength = std::max(s.maxLength, l);
    }
    return s;
}

double boundingBoxDiagonal(const std::vector<Vec3>& pos) {
    if (pos.empty()) return 0.0;
    Vec3 lo = pos.front(), hi = pos.front();
    for (const Vec3& p : pos) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::length(hi - lo);
}

}  // namespace morphkit::headgen
