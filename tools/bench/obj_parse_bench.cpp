// Parse-only benchmark (not a test, not built by CMake): our OBJ scanner and tinyobjloader over the
// same buffers, CPU time, and whether their arrays agree. Build and run from the repository:
//   g++ -O2 -std=c++17 -Ilib/src -Ilib/include -Ibuild/lib/include tools/bench/obj_parse_bench.cpp \
//       lib/src/obj/obj_parse.cpp lib/src/io/input.cpp -ltinyobjloader -o /tmp/obj_parse_bench
//   /tmp/obj_parse_bench ../shared/data/ict-facekit/*.obj      (NOORACLE=1: ours only, for perf)
#include "obj/obj_parse.hpp"
#include "morphkit/morphkit.hpp"
#include <tiny_obj_loader.h>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <cstdio>
using namespace morphkit;
#include <ctime>
#include "io/input.hpp"
static double cpuNow() { timespec t; clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); return t.tv_sec + t.tv_nsec * 1e-9; }
int main(int argc, char** argv) {
  double tNew = 0, tOld = 0; size_t bytes = 0;
  for (int a = 1; a < argc; ++a) {
    std::string t = morphkit::readInputText(argv[a], 1ull<<32).value();
    bytes += t.size();
    auto t0 = cpuNow();
    ObjFile obj; Diagnostics d; obj::ScanOptions o;
    auto r = obj::scanObj(t.data(), t.size(), argv[a], o, obj, d);
    auto t1 = cpuNow();
    tinyobj::ObjReaderConfig c; c.triangulate = false; c.vertex_color = false; tinyobj::ObjReader rd;
    bool ok = getenv("NOORACLE") ? true : rd.ParseFromString(t, "", c);
    auto t2 = cpuNow();
    tNew += (t1 - t0); tOld += (t2 - t1);
    if (!r.ok()) { printf("%s: ours error line %d: %s (oracle ok=%d, v=%zu)\n", argv[a], r.error().line, r.error().message.c_str(), ok, rd.GetAttrib().vertices.size()/3); continue; }
    const auto& at = rd.GetAttrib();
    bool same = obj.positions.size()*3 == at.vertices.size() && !memcmp(obj.positions.data(), at.vertices.data(), at.vertices.size()*4)
      && obj.texcoords.size()*2 == at.texcoords.size() && (at.texcoords.empty() || !memcmp(obj.texcoords.data(), at.texcoords.data(), at.texcoords.size()*4))
      && obj.normals.size()*3 == at.normals.size() && (at.normals.empty() || !memcmp(obj.normals.data(), at.normals.data(), at.normals.size()*4));
    size_t k = 0; bool cs = true;
    for (auto& s : rd.GetShapes()) for (auto& i : s.mesh.indices) { if (k >= obj.corners.size() || obj.corners[k].position != i.vertex_index || obj.corners[k].texcoord != i.texcoord_index || obj.corners[k].normal != i.normal_index) cs = false; ++k; }
    cs = cs && k == obj.corners.size();
    printf("%s: ok=%d same-arrays=%d same-corners=%d warnings=%zu\n", argv[a], ok, same, cs, d.warnings.size());
  }
  printf("bytes %zu  new %.3f s (%.0f MB/s)  tinyobj %.3f s (%.0f MB/s)\n", bytes, tNew, bytes/tNew/1e6, tOld, bytes/tOld/1e6);
}
