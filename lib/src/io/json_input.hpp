// Internal: what every reader of a JSON input file shares (timelines, capture maps, Audio2Face
// takes): messages that point at the place, and schema validation with valijson.
#pragma once

#include "morphkit/morphkit.hpp"

#include <nlohmann/json.hpp>
#include <valijson/schema.hpp>

#include <memory>
#include <string>
#include <utility>

namespace morphkit::jsonin {

// JSON text -> DOM: the depth bounded first (limits.maxJsonDepth), a syntax error or a number beyond
// a double reported with its line and column; `seeDocs` ends the advice.
Result<nlohmann::json> parseText(const std::string& text, const std::string& path, const Limits& limits,
                                 const std::string& seeDocs);
// The value as JSON, cut to a readable length for a one-line message.
std::string shortDump(const nlohmann::json& v);
// 1-based line and column of a byte offset (nlohmann reports the byte after the bad token).
std::pair<int, int> lineColumn(const std::string& text, size_t byte);
std::pair<int, int> lineColumn(const char* text, size_t size, size_t byte);
// An embedded JSON Schema (draft 7), compiled; keep it in a function-local static (parsed once).
std::unique_ptr<valijson::Schema> compileSchema(const char* schemaText);

// The first (innermost) place where `doc` breaks `schema`: its JSON pointer (RFC 6901, "" for the
// root), valijson's description, and the value there (null when the pointer names nothing).
struct SchemaViolation {
    std::string pointer;
    std::string description;
    nlohmann::json value;
};
bool firstViolation(const valijson::Schema& schema, const nlohmann::json& doc, SchemaViolation& out);

}  // namespace morphkit::jsonin
