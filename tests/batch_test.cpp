// Batch manifests (morphkit/batch.hpp): each line's checks, the hash, report lines read back.
#include "batch/batch_internal.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace morphkit;
namespace fs = std::filesystem;

namespace {

// A folder with a tiny neutral and target (a quad) for manifests to name.
fs::path quadFolder() {
    const fs::path dir = fs::temp_directory_path() / ("morphkit-batch-test-" + std::to_string(::getpid()));
    fs::create_directories(dir / "q");
    std::ofstream(dir / "q" / "neutral.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    std::ofstream(dir / "q" / "up.obj") << "v 0 0 0.5\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    std::ofstream(dir / "q" / "in.glb") << "glTF";  // exists: an output that is this file is refused
    return dir;
}

const char* kGood = R"({"command":"build","neutral":"q/neutral.obj","targetsDir":"q","output":"o.glb","options":{"frames":4}})";

}  // namespace

TEST_CASE("batch: SHA-256 of the FIPS 180-2 examples, with and without the SHA extensions", "[batch]") {
    for (const bool portable : {false, true}) {
        INFO("portable " << portable);
        batch::Sha256 empty(portable);
        CHECK(empty.hex() == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
        batch::Sha256 abc(portable);
        abc.add("abc");
        CHECK(abc.hex() == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
        batch::Sha256 two(portable);  // 448 bits: the padding spills into a second block
        two.add("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq");
        CHECK(two.hex() == "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
        batch::Sha256 million(portable);  // a million 'a', fed in uneven pieces
        const std::string piece(9973, 'a');
        size_t left = 1000000;
        for (; left >= piece.size(); left -= piece.size()) million.add(piece);
        million.add(std::string(left, 'a'));
        CHECK(million.hex() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    }
}

TEST_CASE("batch: every bad line is reported with its number, the good ones planned", "[batch]") {
    const fs::path dir = quadFolder();
    const std::string text = std::string(kGood) + "\n" +
                             "\n"  // blank: not a line
                             "{oops\n"
                             R"({"command":"bild","output":"a.glb"})" "\n"
                             R"({"command":"build","neutral":"q/neutral.obj","output":"b.glb","options":{"positionBit":12}})" "\n"
                             R"({"command":"build","neutral":"../x.obj","output":"c.glb"})" "\n"
                             R"({"command":"build","neutral":"q/neutral.obj","output":"o.glb"})" "\n"
                             R"({"command":"animate","input":"q/in.glb","output":"q/in.glb","options":{"frames":4}})" "\n"
                             R"({"command":"build","neutral":"q/neutral.obj","output":"d.glb","options":{"positionBits":30}})" "\n"
                             R"({"command":"build","neutral":"q/neutral.obj","output":"e.glb","neutrl":"x"})" "\n";
    const BatchPlan plan = planBatchText(text, "m.jsonl", dir.string());
    CHECK(plan.lines == 9);
    REQUIRE(plan.jobs.size() == 1);
    CHECK(plan.jobs[0].line == 1);
    CHECK(plan.jobs[0].build.build.targets.size() == 1);  // the folder's OBJs but the neutral
    REQUIRE(plan.invalid.size() == 8);
    std::vector<int> lines;
    for (const auto& e : plan.invalid) {
        CHECK(e.file == "m.jsonl");
        lines.push_back(e.line);
    }
    CHECK(lines == std::vector<int>{3, 4, 5, 6, 7, 8, 9, 10});
    CHECK_THAT(plan.invalid[0].message, Catch::Contains("not a JSON object"));
    CHECK_THAT(plan.invalid[1].advice, Catch::Contains("did you mean \"build\""));
    CHECK_THAT(plan.invalid[2].advice, Catch::Contains("\"positionBits\""));
    CHECK_THAT(plan.invalid[3].message, Catch::Contains("outside"));
    CHECK_THAT(plan.invalid[4].message, Catch::Contains("as line 1 does"));
    CHECK_THAT(plan.invalid[5].message, Catch::Contains("q/in.glb"));  // an output that is its input
    CHECK_THAT(plan.invalid[5].message, Catch::Contains("input"));
    CHECK_THAT(plan.invalid[6].message, Catch::Contains("\"options\": \"positionBits\""));
    CHECK_THAT(plan.invalid[7].advice, Catch::Contains("did you mean \"neutral\""));
    fs::remove_all(dir);
}

// A limit row names the commands it bounds: another command's line refuses it, naming the key.
TEST_CASE("batch: a limit is an option only of the commands it bounds", "[batch]") {
    const fs::path dir = quadFolder();
    const std::string text =
        R"({"command":"extract","input":"q/in.glb","output":"x","options":{"maxFrames":5}})" "\n"
        R"({"command":"build","neutral":"q/neutral.obj","output":"v.glb","options":{"maxValidateBytes":5}})" "\n"
        R"({"command":"extract","input":"q/in.glb","output":"y","options":{"maxInputBytes":100000}})" "\n";
    const BatchPlan plan = planBatchText(text, "m.jsonl", dir.string());
    REQUIRE(plan.invalid.size() == 2);
    CHECK(plan.invalid[0].line == 1);
    CHECK_THAT(plan.invalid[0].message, Catch::Contains("\"maxFrames\" is not an option of extract"));
    CHECK(plan.invalid[1].line == 2);
    CHECK_THAT(plan.invalid[1].message, Catch::Contains("\"maxValidateBytes\" is not an option of build"));
    REQUIRE(plan.jobs.size() == 1);
    CHECK(plan.jobs[0].extract.options.limits.maxInputBytes == 100000);
    fs::remove_all(dir);
}

TEST_CASE("batch: a job runs, then is up to date until an input or the request changes", "[batch]") {
    const fs::path dir = quadFolder();
    auto plan = planBatchText(std::string(kGood) + "\n", "m.jsonl", dir.string());
    REQUIRE(plan.jobs.size() == 1);
    const JobResult first = runBatchJob(plan.jobs[0], 1, false);
    REQUIRE(first.status == JobStatus::Ok);
    CHECK(first.files.size() == 2);  // the output and its sidecar
    CHECK(first.files.back().path == "o.glb.morphkit-hash");
    CHECK(runBatchJob(plan.jobs[0], 1, false).status == JobStatus::Skipped);
    CHECK(runBatchJob(plan.jobs[0], 1, true).status == JobStatus::Ok);  // force
    std::ofstream(dir / "q" / "up.obj", std::ios::app) << "# edited\n";
    CHECK(runBatchJob(plan.jobs[0], 1, false).status == JobStatus::Ok);
    auto other = planBatchText(R"({"command":"build","neutral":"q/neutral.obj","targetsDir":"q","output":"o.glb","options":{"frames":5}})",
                               "m.jsonl", dir.string());
    CHECK(jobHash(other.jobs[0]).value() != jobHash(plan.jobs[0]).value());
    CHECK(runBatchJob(other.jobs[0], 1, false).status == JobStatus::Ok);
    fs::remove_all(dir);
}

TEST_CASE("batch: a report line reads back as it was written", "[batch]") {
    JobResult r;
    r.line = 7, r.command = "build", r.status = JobStatus::Failed, r.exitCode = 3, r.output = "o.glb";
    r.error = Error{ErrorKind::Input, "q/up.obj", 12, "a bad number", "fix it"};
    r.files = {{"o.glb", 10}};
    r.seconds = 0.5, r.threads = 2;
    const std::string line = jobReportJson(r);
    CHECK_THAT(line, Catch::Contains(R"("message":"q/up.obj:12: a bad number")"));
    auto back = jobResultFromJson(line);
    REQUIRE(back);
    CHECK(jobReportJson(back.value()) == line);
    CHECK(!jobResultFromJson("{\"line\": 1"));
}

TEST_CASE("batch: jobs x threads stays within the cores", "[batch]") {
    CHECK(threadsPerJob(2, 2) == 1);
    CHECK(threadsPerJob(1, 8) == 8);
    CHECK(threadsPerJob(3, 8) == 2);
    CHECK(threadsPerJob(16, 4) == 1);
}

TEST_CASE("batch: the run's numbers are checked as morphkit batch checks them", "[batch]") {
    const fs::path dir = quadFolder();
    const BatchPlan plan = planBatchText(std::string(kGood) + "\n{oops\n", "m.jsonl", dir.string());
    REQUIRE(plan.jobs.size() == 1);
    auto ok = batchRunOptions(plan, {4, 2, 1.5, double(64 << 20), {1, 2}});  // line 2: a bad line, still a line
    REQUIRE(ok);
    CHECK(ok.value().jobs == 4);
    CHECK(ok.value().cores == 2);
    CHECK(ok.value().jobMemory == uint64_t(64) << 20);
    CHECK(ok.value().onlyLines == std::vector<int>{1, 2});
    const double nan = std::nan(""), inf = HUGE_VAL;
    for (const auto& [numbers, option] : std::vector<std::pair<BatchRunNumbers, std::string>>{
             {{-1, 0, 0, 0, {}}, "jobs"}, {{2.5, 0, 0, 0, {}}, "jobs"}, {{2000, 0, 0, 0, {}}, "jobs"},
             {{nan, 0, 0, 0, {}}, "jobs"}, {{0, -1, 0, 0, {}}, "cores"}, {{0, inf, 0, 0, {}}, "cores"},
             {{0, 0, nan, 0, {}}, "jobTimeout"}, {{0, 0, inf, 0, {}}, "jobTimeout"}, {{0, 0, -1, 0, {}}, "jobTimeout"},
             {{0, 0, 0, 1, {}}, "jobMemory"}, {{0, 0, 0, 2.5e6, {}}, "jobMemory"}, {{0, 0, 0, 1e300, {}}, "jobMemory"},
             {{0, 0, 0, 0, {0}}, "line"}, {{0, 0, 0, 0, {1.5}}, "line"}, {{0, 0, 0, 0, {3}}, "line"},
             {{0, 0, 0, 0, {1e30}}, "line"}}) {
        auto r = batchRunOptions(plan, numbers);
        REQUIRE_FALSE(r);
        CHECK(r.error().kind == ErrorKind::Usage);
        CHECK(r.error().option == option);
    }
}
