// morphkit-headgen OUTDIR            writes neutral.obj/.mtl, one OBJ per Ekman
//                                    expression, OUTDIR/au/AUxx_*.obj and
//                                    OUTDIR/arkit/<ARKit name>.obj
// morphkit-headgen --render IMGDIR   writes PNG renders (head-*.png,
//                                    expressions.png, action-units.png)
// morphkit-headgen --stats           prints mesh and displacement statistics
// morphkit-headgen --view OUT.png SHAPE YAW SIZE [HALF CX CY]   one view (debugging)
#include "head.hpp"
#include "render.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace morphkit::headgen;

namespace {

bool writeFile(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
        std::fprintf(stderr, "morphkit-headgen: cannot write %s\n", path.string().c_str());
        return false;
    }
    return true;
}

int writeObjs(const fs::path& dir) {
    const HeadMesh mesh = generateHead();
    std::error_code ec;
    fs::create_directories(dir / "au", ec);
    if (!ec) fs::create_directories(dir / "arkit", ec);
    if (ec) {
        std::fprintf(stderr, "morphkit-headgen: cannot create %s: %s\n", dir.string().c_str(),
                     ec.message().c_str());
        return 1;
    }
    // Each folder is a rig of its own (--targets-dir): its OBJs, the material and its texture.
    const std::string mtl = toMtl(mesh);
    bool ok = true;
    const Image eyes = eyeTexture();
    for (const fs::path& d : {dir, dir / "au", dir / "arkit"}) {
        ok = ok && writeFile(d / "neutral.mtl", mtl);
        const fs::path png = d / kEyeTextureFile;
        if (ok && !writePng(png.string(), eyes)) {
            std::fprintf(stderr, "morphkit-headgen: cannot write %s\n", png.string().c_str());
            ok = false;
        }
    }
    ok = ok && writeFile(dir / "neutral.obj", toObj(mesh, mesh.positions, "neutral.mtl"));
    for (const Expression& e : expressions())
        ok = ok && writeFile(dir / (std::string(e.name) + ".obj"),
                             toObj(mesh, expressionPositions(mesh, e), "neutral.mtl"));
    for (const ActionUnitInfo& au : actionUnits())
        ok = ok && writeFile(dir / "au" / (std::string(au.fileStem) + ".obj"),
                             toObj(mesh, actionUnitPositions(mesh, au.id), "neutral.mtl"));
    for (const ArkitShapeInfo& a : arkitShapes())
        ok = ok && writeFile(dir / "arkit" / (a.name + ".obj"),
                             toObj(mesh, arkitPositions(mesh, a.name), "neutral.mtl"));
    if (!ok) return 1;
    std::printf("wrote %zu expressions + %zu action units + %zu ARKit shapes to %s (%zu vertices, %zu faces)\n",
                expressions().size(), actionUnits().size(), arkitShapes().size(), dir.string().c_str(),
                mesh.positions.size(), mesh.faces.size());
    return 0;
}

Image frontAndThreeQuarter(const HeadMesh& mesh, const std::vector<Vec3>& pos, int size) {
    Image out(2 * size, size);
    RenderOptions o;
    o.size = size;
    blit(out, renderHead(mesh, pos, o), 0, 0);
    o.yawDeg = -35.0;
    blit(out, renderHead(mesh, pos, o), size, 0);
    return out;
}

int writeRenders(const fs::path& dir) {
    const HeadMesh mesh = generateHead();
    std::error_code ec;
    fs::create_directories(dir, ec);
    const int cell = 256;
    bool ok = writePng((dir / "head-neutral.png").string(),
                       frontAndThreeQuarter(mesh, mesh.positions, cell));
    // Contact sheet: 4 x 2 cells.
    Image sheet(4 * cell, 2 * cell);
    RenderOptions o;
    o.size = cell;
    auto place = [&](int k, const std::vector<Vec3>& pos, const std::string& label, double yaw) {
        o.yawDeg = yaw;
        Image img = renderHead(mesh, pos, o);
        drawText(img, 8, 8, label, 2, 60, 60, 70);
        blit(sheet, img, (k % 4) * cell, (k / 4) * cell);
    };
    place(0, mesh.positions, "neutral", 0.0);
    const char* order[] = {"happiness", "surprise", "sadness", "fear", "anger", "disgust"};
    int k = 1;
    for (const char* name : order) {
        for (const Expression& e : expressions()) {
            if (std::strcmp(e.name, name) != 0) continue;
            const auto pos = expressionPositions(mesh, e);
            place(k++, pos, name, 0.0);
            ok = ok && writePng((dir / ("head-" + std::string(name) + ".png")).string(),
                                frontAndThreeQuarter(mesh, pos, cell));
        }
    }
    place(7, mesh.positions, "neutral 3/4", -35.0);
    ok = ok && writePng((dir / "expressions.png").string(), sheet);

    // Action units: 6 x 2 cells, smaller.
    const int auCell = 192;
    Image aus(6 * auCell, 2 * auCell);
    RenderOptions ao;
    ao.size = auCell;
    int n = 0;
    for (const ActionUnitInfo& au : actionUnits()) {
        Image img = renderHead(mesh, actionUnitPositions(mesh, au.id), ao);
        drawText(img, 6, 6, "AU" + std::to_string(au.facsNumber), 2, 60, 60, 70);
        blit(aus, img, (n % 6) * auCell, (n / 6) * auCell);
        ++n;
    }
    ok = ok && writePng((dir / "action-units.png").string(), aus);
    if (!ok) {
        std::fprintf(stderr, "morphkit-headgen: cannot write PNGs to %s\n", dir.string().c_str());
        return 1;
    }
    std::printf("wrote renders to %s\n", dir.string().c_str());
    return 0;
}

int printStats() {
    const HeadMesh mesh = generateHead();
    std::size_t quads = 0;
    for (const Face& f : mesh.faces) quads += f.count == 4 ? 1 : 0;
    const double diag = boundingBoxDiagonal(mesh.positions);
    std::printf("vertices %zu  texcoords %zu  faces %zu (quads %zu)  bbox diagonal %.4f m\n",
                mesh.positions.size(), mesh.texcoords.size(), mesh.faces.size(), quads, diag);
    std::printf("%-26s %8s %10s\n", "shape", "moved", "max [mm]");
    for (const ActionUnitInfo& au : actionUnits()) {
        const auto s = displacementStats(mesh.positions, actionUnitPositions(mesh, au.id));
        std::printf("%-26s %8zu %10.2f\n", au.fileStem, s.moved, s.maxLength * 1000.0);
    }
    for (const Expression& e : expressions()) {
        const auto s = displacementStats(mesh.positions, expressionPositions(mesh, e));
        std::printf("%-26s %8zu %10.2f\n", e.name, s.moved, s.maxLength * 1000.0);
    }
    for (const ArkitShapeInfo& a : arkitShapes()) {
        const auto s = displacementStats(mesh.positions, arkitPositions(mesh, a.name));
        std::printf("%-26s %8zu %10.2f\n", a.name.c_str(), s.moved, s.maxLength * 1000.0);
    }
    return 0;
}

// Debug helper: one large view of a shape (neutral, expression, AU stem or ARKit name).
int writeView(const char* path, const char* shape, double yaw, int size, double half, double cx,
              double cy) {
    const HeadMesh mesh = generateHead();
    std::vector<Vec3> pos = mesh.positions;
    for (const Expression& e : expressions())
        if (std::strcmp(e.name, shape) == 0) pos = expressionPositions(mesh, e);
    for (const ActionUnitInfo& au : actionUnits())
        if (std::strcmp(au.fileStem, shape) == 0) pos = actionUnitPositions(mesh, au.id);
    for (const ArkitShapeInfo& a : arkitShapes())
        if (a.name == shape) pos = arkitPositions(mesh, a.name);
    RenderOptions o;
    o.size = size;
    o.yawDeg = yaw;
    o.halfExtent = half;
    o.centerX = cx;
    o.centerY = cy;
    return writePng(path, renderHead(mesh, pos, o)) ? 0 : 1;
}

void usage() {
    std::fprintf(stderr,
                 "usage: morphkit-headgen OUTDIR\n"
                 "       morphkit-headgen --render IMGDIR\n"
                 "       morphkit-headgen --stats\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && std::strcmp(argv[1], "--stats") == 0) return printStats();
    if (argc == 3 && std::strcmp(argv[1], "--render") == 0) return writeRenders(argv[2]);
    if (argc >= 6 && std::strcmp(argv[1], "--view") == 0)
        return writeView(argv[2], argv[3], std::atof(argv[4]), std::atoi(argv[5]),
                         argc > 6 ? std::atof(argv[6]) : 0.15, argc > 7 ? std::atof(argv[7]) : 0.0,
                         argc > 8 ? std::atof(argv[8]) : -0.02);
    if (argc == 2 && argv[1][0] != '-') return writeObjs(argv[1]);
    usage();
    return 2;
}
