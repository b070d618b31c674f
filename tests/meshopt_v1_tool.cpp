// Test helper for tests/e2e/meshopt_v1.test.mjs: runs morphkit's meshopt encoders and decoders on
// raw streams so the Node test can compare them bit for bit with npm meshoptimizer 1.3.0.
// Usage: meshopt_v1_tool JOBS.json, a JSON array of jobs, each one of
//   {"op": "encode", "mode": "ATTRIBUTES"|"TRIANGLES", "count": N, "stride": S, "in": raw, "out": file}
//   {"op": "decode", "mode": M, "filter": F, "count": N, "stride": S, "in": stream, "out": raw}
// ATTRIBUTES encodes with the KHR vertex codec version 1 (what --meshopt-extension khr writes),
// TRIANGLES with meshoptimizer 0.18's index codec version 1 (what both extensions write); decode is
// the glTF reader's KHR_meshopt_compression path (meshoptDecodeView). A failed decode writes no
// output and prints "JOB i: message"; the exit code is 1 when any job failed.
#include "compress/meshopt_decode.hpp"
#include "compress/meshopt_v1.hpp"

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

std::vector<uint8_t> readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::string runJob(const nlohmann::json& job) {
    const std::string op = job.at("op"), mode = job.at("mode");
    const size_t count = job.at("count"), stride = job.at("stride");
    const std::vector<uint8_t> in = readFile(job.at("in"));
    std::vector<uint8_t> out;
    if (op == "encode" && mode == "ATTRIBUTES") {
        if (in.size() != count * stride) return "input is not count x stride bytes";
        out = morphkit::encodeVertexStreamV1(in.data(), count, stride);
    } else if (op == "encode" && mode == "TRIANGLES") {
        if (in.size() != count * 4 || count % 3 != 0) return "input is not count uint32 indices, count % 3 == 0";
        std::vector<unsigned> idx(count);
        std::memcpy(idx.data(), in.data(), in.size());
        unsigned maxIndex = 0;
        for (unsigned i : idx) maxIndex = std::max(maxIndex, i);
        meshopt_encodeIndexVersion(1);
        out.resize(meshopt_encodeIndexBufferBound(count, size_t(maxIndex) + 1));
        out.resize(meshopt_encodeIndexBuffer(out.data(), out.size(), idx.data(), count));
    } else if (op == "decode") {
        out.resize(count * stride);
        auto rc = morphkit::meshoptDecodeView(out.data(), count, stride, mode, job.value("filter", "NONE"), in.data(),
                                              in.size(), morphkit::MeshoptExtension::Khr);
        if (!rc) return rc.error().message;
    } else {
        return "unknown op/mode";
    }
    writeFile(job.at("out"), out);
    return {};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: meshopt_v1_tool JOBS.json\n");
        return 2;
    }
    std::ifstream in(argv[1]);
    const nlohmann::json jobs = nlohmann::json::parse(in);
    int failed = 0;
    for (size_t i = 0; i < jobs.size(); ++i) {
        const std::string problem = runJob(jobs[i]);
        if (!problem.empty()) {
            std::printf("JOB %zu: %s\n", i, problem.c_str());
            ++failed;
        }
    }
    return failed ? 1 : 0;
}
