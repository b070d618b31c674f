#include "io/json_input.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace morphkit::jsonin {
namespace {

using json = nlohmann::json;

// RFC 6901: '~' -> "~0", '/' -> "~1".
std::string pointerToken(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
}

// valijson's context is {"<root>", "[clips]", "[0]", ...}: strip the brackets, join as a pointer.
std::string pointerOf(const std::vector<std::string>& context) {
    std::string pointer;
    for (size_t i = 1; i < context.size(); ++i) {
        const std::string& c = context[i];
        pointer += "/" + pointerToken(c.size() >= 2 && c.front() == '[' && c.back() == ']' ? c.substr(1, c.size() - 2) : c);
    }
    return pointer;
}

}  // namespace

std::string shortDump(const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

std::pair<int, int> lineColumn(const std::string& text, size_t byte) {
    int line = 1, column = 1;
    for (size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') line++, column = 1;
        else column++;
    }
    return {line, column};
}

std::unique_ptr<valijson::Schema> compileSchema(const char* schemaText) {
    auto s = std::make_unique<valijson::Schema>();  // neither copyable nor movable
    const json doc = json::parse(schemaText);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(adapter, *s);
    return s;
}

bool firstViolation(const valijson::Schema& schema, const json& doc, SchemaViolation& out) {
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    if (validator.validate(schema, adapter, &results)) return false;
    // valijson lists the innermost failure first; the rest are its enclosing "failed to validate" echoes.
    valijson::ValidationResults::Error first;
    results.popError(first);
    out.pointer = pointerOf(first.context);
    out.description = first.description;
    out.value = json();
    try {
        out.value = doc.at(json::json_pointer(out.pointer));
    } catch (const json::exception&) {
    }
    return true;
}

}  // namespace morphkit::jsonin
