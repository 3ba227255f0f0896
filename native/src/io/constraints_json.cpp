#include "cuv/io/constraints_json.h"

#include <climits>
#include <cmath>
#include <set>

#include "cuv/errors.h"

namespace cuv {
namespace {

using nlohmann::json;

struct Reader {
  const json& item;
  std::string name;  // "constraint 3"

  [[noreturn]] void fail(const std::string& what) const { throw InputError(name + ": " + what); }

  const json& get(const char* key) const {
    if (!item.contains(key)) fail(std::string("missing \"") + key + "\"");
    return item[key];
  }
  static bool is_int(const json& v) {
    return (v.is_number_integer() || v.is_number_unsigned()) && v.get<long long>() >= INT_MIN &&
           v.get<long long>() <= INT_MAX;
  }
  int integer(const json& v, const std::string& key) const {
    if (!is_int(v)) fail("\"" + key + "\" must be an integer index");
    return v.get<int>();
  }
  std::vector<int> indices(const char* key) const {
    const json& v = get(key);
    if (!v.is_array()) fail(std::string("\"") + key + "\" must be an array of indices");
    std::vector<int> out;
    for (const json& x : v) out.push_back(integer(x, key));
    return out;
  }
  double number(const char* key) const {
    const json& v = get(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(std::string("\"") + key + "\" must be a finite number");
    return v.get<double>();
  }
  void only_keys(std::set<std::string> allowed) const {
    allowed.insert("type");
    for (const auto& kv : item.items())
      if (!allowed.count(kv.key())) fail("unknown key \"" + kv.key() + "\"");
  }
};

Constraint parse_one(const json& item, int index) {
  const std::string name = "constraint " + std::to_string(index);
  if (!item.is_object()) throw InputError(name + ": must be an object with a \"type\"");
  Reader r{item, name};
  const json& type = r.get("type");
  if (!type.is_string()) r.fail("\"type\" must be a string");
  const std::string t = type.get<std::string>();
  Constraint c;
  if (t == "line") {
    c.type = ConstraintType::Line;
    r.only_keys({"vertices", "axis", "sense"});
    c.vertices = r.indices("vertices");
    if (item.contains("axis")) {
      const json& a = item["axis"];
      if (!a.is_string() || (a != "u" && a != "v")) r.fail("\"axis\" must be \"u\" or \"v\"");
      c.axis = a.get<std::string>()[0];
    }
    if (item.contains("sense")) {
      const json& s = item["sense"];
      if (!c.axis) r.fail("\"sense\" needs an \"axis\"");
      if (!s.is_number_integer() || (s != 1 && s != -1)) r.fail("\"sense\" must be 1 or -1");
      c.sense = s.get<int>();
    }
  } else if (t == "circle") {
    c.type = ConstraintType::Circle;
    r.only_keys({"vertices"});
    c.vertices = r.indices("vertices");
    c.closed = true;
  } else if (t == "shape") {
    c.type = ConstraintType::Shape;
    r.only_keys({"vertices"});
    c.vertices = r.indices("vertices");
    if (c.vertices.size() > 2 && c.vertices.front() == c.vertices.back()) {
      c.vertices.pop_back();
      c.closed = true;
    }
  } else if (t == "region") {
    c.type = ConstraintType::Region;
    r.only_keys({"faces"});
    c.faces = r.indices("faces");
    if (c.faces.empty()) r.fail("\"faces\" is empty");
  } else if (t == "angle") {
    c.type = ConstraintType::Angle;
    r.only_keys({"edges", "degrees"});
    const json& e = r.get("edges");
    if (!e.is_array() || e.size() != 2 || !e[0].is_array() || e[0].size() != 2 ||
        !e[1].is_array() || e[1].size() != 2)
      r.fail("\"edges\" must be two vertex pairs [[a, b], [c, d]]");
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) c.edges[i][k] = r.integer(e[i][k], "edges");
    c.degrees = r.number("degrees");
  } else if (t == "pin") {
    c.type = ConstraintType::Pin;
    r.only_keys({"vertex", "uv"});
    c.vertex = r.integer(r.get("vertex"), "vertex");
    const json& uv = r.get("uv");
    if (!uv.is_array() || uv.size() != 2 || !uv[0].is_number() || !uv[1].is_number() ||
        !std::isfinite(uv[0].get<double>()) || !std::isfinite(uv[1].get<double>()))
      r.fail("\"uv\" must be two finite numbers");
    c.uv = Eigen::Vector2d(uv[0].get<double>(), uv[1].get<double>());
  } else {
    r.fail("unknown type \"" + t + "\" (expected line, circle, angle, shape, region, pin)");
  }
  return c;
}

}  // namespace

std::vector<Constraint> constraints_from_json(const json& constraints) {
  if (!constraints.is_array()) throw InputError("\"constraints\" must be an array");
  std::vector<Constraint> out;
  for (size_t i = 0; i < constraints.size(); ++i)
    out.push_back(parse_one(constraints[i], static_cast<int>(i)));
  return out;
}

}  // namespace cuv
