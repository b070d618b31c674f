#include "morphkit/morphkit.hpp"
#include <catch2/catch.hpp>
using namespace morphkit;
TEST_CASE("placeholder: a triangle parses") {
    Diagnostics d;
    auto obj = parseObjText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "", "t.obj", ".", d);
    REQUIRE(obj.ok());
    CHECK(obj.value().positions.size() == 3);
}
