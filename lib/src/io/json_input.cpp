#include "io/json_input.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include <cmath>
#include <cstdlib>
#include "io/input.hpp"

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

// The first number outside strings that does not fit a double (1e400), as (line, column, text);
// line 0 when there is none. nlohmann refuses such a number without saying where it is.
struct NumberAt {
    int line = 0, column = 0;
    std::string text;
};
NumberAt firstOverflowingNumber(const std::string& text) {
    int line = 1, column = 1;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i, ++column) {
        const char c = text[i];
        if (c == '\n') {
            ++line, column = 0;
            continue;
        }
        if (inString) {
            if (c == '\\') ++i, ++column;
            else if (c == '"') inString = false;
            continue;
        }
        if (c == '"') inString = true;
        if (c != '-' && !(c >= '0' && c <= '9')) continue;
        size_t end = i;
        auto numeric = [](char x) { return (x >= '0' && x <= '9') || x == '+' || x == '-' || x == '.' || x == 'e' || x == 'E'; };
        while (end < text.size() && numeric(text[end])) ++end;
        const std::string number = text.substr(i, end - i);
        if (!std::isfinite(std::strtod(number.c_str(), nullptr))) return {line, column, number};
        column += int(end - i) - 1;
        i = end - 1;
    }
    return {};
}

}  // namespace

Result<json> parseText(const std::string& text, const std::string& path, const Limits& limits,
                       const std::string& seeDocs) {
    // nlohmann recurses per nesting level: bound the depth before it sees the text.
    if (auto ok = checkJsonDepth(text.data(), text.size(), limits.maxJsonDepth, path); !ok) return ok.error();
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        const auto [line, column] = lineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
        std::string what = e.what();
        if (const size_t at = what.find(": syntax error"); at != std::string::npos) what = what.substr(at + 2);
        return Error{ErrorKind::Input, path, line, "column " + std::to_string(column) + ": not valid JSON: " + what,
                     "fix the JSON syntax; " + seeDocs};
    } catch (const json::exception& e) {  // out_of_range.406: a number beyond a double
        const NumberAt at = firstOverflowingNumber(text);
        if (at.line == 0)
            return Error{ErrorKind::Input, path, 0, std::string("not valid JSON: ") + e.what(), seeDocs};
        return Error{ErrorKind::Input, path, at.line,
                     "column " + std::to_string(at.column) + ": the number " + at.text +
                         " is too large for a double (largest: about 1.8e308)",
                     "write a number in range; key times, frames and weights are stored as floats in glTF"};
    }
}

std::string shortDump(const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

std::pair<int, int> lineColumn(const std::string& text, size_t byte) {
    return lineColumn(text.data(), text.size(), byte);
}

std::pair<int, int> lineColumn(const char* text, size_t size, size_t byte) {
    int line = 1, column = 1;
    for (size_t i = 0; i < byte && i < size; ++i) {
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
