#include "smc/synth/emit/gain_set.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "smc/synth/emit/sha256.hpp"

namespace smc::synth::emit {
namespace {

using ojson = nlohmann::ordered_json;
constexpr const char* kSchema = "smcsynth.gains/1";

std::string full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// C comment text: no "*/", printable ASCII.
std::string comment_safe(std::string s) {
  for (auto& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = ' ';
  }
  std::string::size_type p;
  while ((p = s.find("*/")) != std::string::npos) s.replace(p, 2, "* /");
  return s;
}

/// C string literal content (escape backslash and quote).
std::string c_string(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) ? '?' : c;
  }
  return out;
}

ojson document_without_content_hash(const GainSet& g) {
  ojson j;
  j["schema"] = kSchema;
  j["controller"] = g.controller;
  j["recipe"] = g.recipe;
  j["system"] = g.system;
  ojson gains = ojson::object();
  ojson units = ojson::object();
  ojson descriptions = ojson::object();
  for (const auto& v : g.gains) {
    gains[v.name] = v.value;
    units[v.name] = v.unit;
    descriptions[v.name] = v.description;
  }
  j["gains"] = gains;
  j["units"] = units;
  j["descriptions"] = descriptions;
  ojson certs = ojson::array();
  for (const auto& c : g.certificates) {
    ojson cj;
    cj["name"] = c.name;
    cj["method"] = c.method;
    cj["holds"] = c.holds;
    cj["margin"] = std::isfinite(c.margin) ? ojson(c.margin) : ojson(nullptr);
    cj["detail"] = c.detail;
    certs.push_back(cj);
  }
  j["certificates"] = certs;
  j["provenance"] = {{"tool_version", g.provenance.tool_version},
                     {"design_file", g.provenance.design_file},
                     {"design_sha256", g.provenance.design_sha256},
                     {"date", g.provenance.date}};
  j["gains_sha256"] = g.gains_sha256();
  return j;
}

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

const ojson& field(const ojson& j, const char* key, ojson::value_t type, const std::string& path,
                   const std::string& where = "") {
  const std::string name = where.empty() ? std::string(key) : where + "." + key;
  if (!j.is_object() || !j.contains(key)) bad(path, "missing field '" + name + "'");
  const ojson& v = j.at(key);
  const bool ok = type == ojson::value_t::number_float ? v.is_number() : v.type() == type;
  if (!ok) bad(path, "field '" + name + "' has the wrong type (" + std::string(v.type_name()) + ")");
  return v;
}

}  // namespace

void GainSet::validate() const {
  if (!is_identifier(controller)) throw std::invalid_argument("controller: expected a C identifier, got '" + controller + "'");
  if (!is_identifier(recipe)) throw std::invalid_argument("recipe: expected a C identifier, got '" + recipe + "'");
  std::set<std::string> seen;
  for (const auto& v : gains) {
    if (!is_identifier(v.name)) throw std::invalid_argument("gains: '" + v.name + "' is not a C identifier");
    if (!seen.insert(v.name).second) throw std::invalid_argument("gains: '" + v.name + "' appears twice");
    if (!std::isfinite(v.value)) throw std::invalid_argument("gains." + v.name + ": not finite");
  }
  if (gains.empty()) throw std::invalid_argument("gains: empty gain set");
}

double GainSet::value(const std::string& name) const {
  for (const auto& v : gains) {
    if (v.name == name) return v.value;
  }
  throw std::invalid_argument("gain set has no gain '" + name + "'");
}

std::string GainSet::gains_sha256() const {
  std::string canon = "controller=" + controller + "\n";
  for (const auto& v : gains) canon += v.name + "=" + full(v.value) + "\n";
  return sha256_hex(canon);
}

std::string to_gains_json(const GainSet& g) {
  g.validate();
  ojson j = document_without_content_hash(g);
  j["content_sha256"] = sha256_hex(j.dump());
  return j.dump(2) + "\n";
}

std::string to_gains_header(const GainSet& g, const std::string& prefix_in) {
  g.validate();
  const std::string prefix = prefix_in.empty() ? g.recipe : prefix_in;
  if (!is_identifier(prefix)) throw std::invalid_argument("prefix: expected a C identifier, got '" + prefix + "'");
  const std::string P = "SMCSYNTH_" + upper(prefix);
  const std::string guard = P + "_GAINS_H";
  std::ostringstream h;
  h << "/* Generated by smcsynth " << comment_safe(g.provenance.tool_version) << " (synth design) - do not edit.\n"
    << " * System:      " << comment_safe(g.system) << "\n"
    << " * Controller:  smc_" << g.controller << " (smc/runtime/smc_runtime.h)\n"
    << " * Design file: " << comment_safe(g.provenance.design_file) << "\n"
    << " * Design hash: sha256 " << g.provenance.design_sha256 << "\n"
    << " * Date:        " << comment_safe(g.provenance.date) << "\n"
    << " * Certificates:\n";
  for (const auto& c : g.certificates) {
    h << " *   [" << (c.holds ? "holds" : "FAILS") << "] " << comment_safe(c.name) << " (" << comment_safe(c.method)
      << "), margin " << full(c.margin) << "\n";
  }
  h << " */\n#ifndef " << guard << "\n#define " << guard << "\n\n#include \"smc/runtime/smc_runtime.h\"\n\n";
  h << "/* SHA-256 of the gain values (gains.json: gains_sha256); log it to identify the gain set. */\n";
  h << "#define " << P << "_GAINS_SHA256 \"" << g.gains_sha256() << "\"\n";
  h << "#define " << P << "_DESIGN_SHA256 \"" << g.provenance.design_sha256 << "\"\n";
  h << "#define " << P << "_TOOL_VERSION \"" << c_string(g.provenance.tool_version) << "\"\n\n";
  for (const auto& v : g.gains) {
    h << "#define " << P << "_" << upper(v.name) << " (" << full(v.value) << ") /* " << comment_safe(v.unit)
      << (v.description.empty() ? "" : ": " + comment_safe(v.description)) << " */\n";
  }
  h << "\n/* The gain set as the runtime's struct (fields in declaration order). */\n";
  h << "static inline smc_" << g.controller << "_gains smcsynth_" << prefix << "_gains(void) {\n";
  h << "  smc_" << g.controller << "_gains g = {\n";
  for (std::size_t i = 0; i < g.gains.size(); ++i) {
    h << "      " << P << "_" << upper(g.gains[i].name) << (i + 1 < g.gains.size() ? "," : "") << " /* "
      << g.gains[i].name << " */\n";
  }
  h << "  };\n  return g;\n}\n\n#endif /* " << guard << " */\n";
  return h.str();
}

GainSet load_gains_json(const std::string& text, const std::string& path) {
  ojson j;
  try {
    j = ojson::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax (parse_error), number overflow (out_of_range)
    std::string what = e.what();
    for (auto& c : what) {
      if (c == '\n') c = ' ';
    }
    bad(path, "not valid JSON (truncated or corrupted?): " + what);
  }
  if (!j.is_object()) bad(path, "expected a JSON object");
  const std::string schema = field(j, "schema", ojson::value_t::string, path).get<std::string>();
  if (schema != kSchema) bad(path, "schema is '" + schema + "', expected '" + kSchema + "'");
  GainSet g;
  g.controller = field(j, "controller", ojson::value_t::string, path).get<std::string>();
  g.recipe = field(j, "recipe", ojson::value_t::string, path).get<std::string>();
  g.system = field(j, "system", ojson::value_t::string, path).get<std::string>();
  const ojson& gains = field(j, "gains", ojson::value_t::object, path);
  const ojson& units = field(j, "units", ojson::value_t::object, path);
  const ojson& desc = field(j, "descriptions", ojson::value_t::object, path);
  for (auto it = gains.begin(); it != gains.end(); ++it) {
    if (!it.value().is_number()) bad(path, "gains." + it.key() + ": expected a number");
    GainValue v;
    v.name = it.key();
    v.value = it.value().get<double>();
    v.unit = field(units, it.key().c_str(), ojson::value_t::string, path, "units").get<std::string>();
    v.description = field(desc, it.key().c_str(), ojson::value_t::string, path, "descriptions").get<std::string>();
    g.gains.push_back(v);
  }
  for (const auto& c : field(j, "certificates", ojson::value_t::array, path)) {
    CertificateRecord r;
    r.name = field(c, "name", ojson::value_t::string, path, "certificates[]").get<std::string>();
    r.method = field(c, "method", ojson::value_t::string, path, "certificates[]").get<std::string>();
    r.holds = field(c, "holds", ojson::value_t::boolean, path, "certificates[]").get<bool>();
    if (!c.contains("margin")) bad(path, "missing field 'certificates[].margin'");
    r.margin = c.at("margin").is_number() ? c.at("margin").get<double>() : std::nan("");
    r.detail = field(c, "detail", ojson::value_t::string, path, "certificates[]").get<std::string>();
    g.certificates.push_back(r);
  }
  const ojson& prov = field(j, "provenance", ojson::value_t::object, path);
  g.provenance.tool_version = field(prov, "tool_version", ojson::value_t::string, path, "provenance").get<std::string>();
  g.provenance.design_file = field(prov, "design_file", ojson::value_t::string, path, "provenance").get<std::string>();
  g.provenance.design_sha256 = field(prov, "design_sha256", ojson::value_t::string, path, "provenance").get<std::string>();
  g.provenance.date = field(prov, "date", ojson::value_t::string, path, "provenance").get<std::string>();
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    bad(path, e.what());
  }
  const std::string stored_gains = field(j, "gains_sha256", ojson::value_t::string, path).get<std::string>();
  if (stored_gains != g.gains_sha256()) bad(path, "gains_sha256 does not match the gain values (edited or corrupted)");
  const std::string stored_content = field(j, "content_sha256", ojson::value_t::string, path).get<std::string>();
  ojson rest = j;
  rest.erase("content_sha256");
  if (stored_content != sha256_hex(rest.dump())) {
    bad(path, "content_sha256 does not match the document (edited or corrupted)");
  }
  // Recompute from the parsed set: catches fields the schema would silently drop.
  if (sha256_hex(document_without_content_hash(g).dump()) != stored_content) {
    bad(path, "unexpected fields or field order (not written by smcsynth)");
  }
  return g;
}

GainSet load_gains_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "cannot read the gain file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_gains_json(ss.str(), path);
}

std::string provenance_date() {
  std::time_t t = std::time(nullptr);
  if (const char* env = std::getenv("SOURCE_DATE_EPOCH"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(env, &end, 10);
    if (*end != '\0' || v < 0 || errno != 0) {
      throw std::invalid_argument(std::string("SOURCE_DATE_EPOCH: expected a non-negative integer (seconds), got '") +
                                  env + "'");
    }
    t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

}  // namespace smc::synth::emit
