#include "cuv/io/mesh_readers.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "cuv/errors.h"

namespace cuv {
namespace {

// Header counts of a corrupt file can be huge; they are only a hint.
constexpr size_t kReserveAtMost = 1 << 20;

std::string str(long long i) { return std::to_string(i); }

// Whitespace-separated tokens of a text, with line numbers; `#` starts a
// comment to the end of the line when `comments` is set.
class Tokens {
 public:
  Tokens(const std::string& text, size_t start, int line, bool comments)
      : text_(text), pos_(start), line_(line), comments_(comments) {}

  // The next token, or false at the end of the text.
  bool next(std::string& token) {
    skip_space();
    if (pos_ >= text_.size()) return false;
    const size_t begin = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
           !(comments_ && text_[pos_] == '#'))
      ++pos_;
    token.assign(text_, begin, pos_ - begin);
    return true;
  }
  // Drops the rest of the current line (a vertex's colours, a face's colour).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  int line() const { return line_; }

 private:
  void skip_space() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (comments_ && c == '#') {
        skip_line();
      } else {
        break;
      }
    }
  }
  const std::string& text_;
  size_t pos_;
  int line_;
  bool comments_;
};

// A whole token as a double ("nan" and "inf" included: validation names them).
// std::from_chars first (the CLI's read of a 1M-face OFF 0.38 -> 0.28 s),
// the same correctly rounded value; strtod for what it leaves (a leading
// '+', hex, overflow to +-inf).
bool parse_double(const std::string& token, double& x) {
  if (token.empty()) return false;
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, x);
  if (ec == std::errc() && ptr == last) return true;
  errno = 0;
  char* end = nullptr;
  x = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size();  // overflow gives +-inf: kept, reported later
}

bool parse_long(const std::string& token, long long& x) {
  if (token.empty()) return false;
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, x);
  if (ec == std::errc() && ptr == last) return true;
  errno = 0;
  char* end = nullptr;
  x = std::strtoll(token.c_str(), &end, 10);  // ('+' first; out of range: false)
  return end == token.c_str() + token.size() && errno == 0;
}

// ---- values ------------------------------------------------------------------

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

size_t scalar_size(Scalar t) {
  switch (t) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 1;
}

bool is_integer(Scalar t) { return t != Scalar::Float32 && t != Scalar::Float64; }

enum class Encoding { Ascii, Little, Big };

// The values of a data section one at a time, in any encoding (PLY's data,
// binary OFF's little-endian words).
class DataValues {
 public:
  DataValues(const std::string& text, size_t start, int line, Encoding encoding, const std::string& fail)
      : text_(text), tokens_(text, start, line, false), pos_(start), encoding_(encoding), fail_(fail),
        swap_(encoding != Encoding::Ascii && (encoding == Encoding::Big) != big_endian_host()) {}

  // Returns false at the end of the data.
  bool value(Scalar type, double& x) {
    if (encoding_ == Encoding::Ascii) {
      std::string token;
      if (!tokens_.next(token)) return false;
      if (!parse_double(token, x) || (is_integer(type) && !(x == std::floor(x)))) {
        throw InputError(fail_ + "line " + str(tokens_.line()) + ": \"" + token + "\" is not a " +
                         (is_integer(type) ? "whole number" : "number"));
      }
      return true;
    }
    const size_t n = scalar_size(type);
    if (pos_ + n > text_.size()) return false;
    unsigned char b[8];
    std::memcpy(b, text_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(b, b + n);
    switch (type) {
      case Scalar::Int8: { int8_t v; std::memcpy(&v, b, 1); x = v; break; }
      case Scalar::UInt8: { uint8_t v; std::memcpy(&v, b, 1); x = v; break; }
      case Scalar::Int16: { int16_t v; std::memcpy(&v, b, 2); x = v; break; }
      case Scalar::UInt16: { uint16_t v; std::memcpy(&v, b, 2); x = v; break; }
      case Scalar::Int32: { int32_t v; std::memcpy(&v, b, 4); x = v; break; }
      case Scalar::UInt32: { uint32_t v; std::memcpy(&v, b, 4); x = v; break; }
      case Scalar::Float32: { float v; std::memcpy(&v, b, 4); x = v; break; }
      case Scalar::Float64: { std::memcpy(&x, b, 8); break; }
    }
    return true;
  }
  // Bytes (binary) or characters (ASCII) left: an upper bound on the values left.
  size_t left() const { return text_.size() - std::min(text_.size(), pos_); }

 private:
  const std::string& text_;
  Tokens tokens_;
  size_t pos_;
  Encoding encoding_;
  std::string fail_;
  bool swap_;  // the file's byte order is not the host's

  static bool big_endian_host() {
    const uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 0;
  }
};

// ---- OFF --------------------------------------------------------------------

// Binary OFF as OpenMesh reads and writes it (the reader this one replaced,
// whose loops trusted the counts: a face of 2^29 vertices in 71 bytes took
// 2 GB, found by tests/fuzz): after the header line, little-endian int32
// vertex, face and edge counts; per vertex float32 x y z, then a float32
// normal (N), int32 r g b (C) and float32 s t (ST); per face an int32 count
// and that many int32 indices, no colour. Every count is checked against the
// bytes left before anything is read or reserved.
void read_off_binary(const std::string& path, const std::string& text, size_t start, bool normals,
                     bool colours, bool texcoords, PolygonMesh& out) {
  const std::string fail = path + ": not a readable binary off file: ";
  DataValues words(text, start, 0, Encoding::Little, fail);
  double counts[3];
  for (double& c : counts)
    if (!words.value(Scalar::Int32, c)) throw InputError(fail + "the file ends before the vertex, face and edge counts");
  const long long n_vertices = static_cast<long long>(counts[0]), n_faces = static_cast<long long>(counts[1]);
  if (n_vertices < 0 || n_faces < 0) {
    throw InputError(fail + "negative counts (" + str(n_vertices) + " vertices, " + str(n_faces) + " faces)");
  }
  const size_t per_vertex = 3 + (normals ? 3 : 0) + (colours ? 3 : 0) + (texcoords ? 2 : 0);  // 4-byte words
  const size_t words_left = words.left() / 4;
  if (static_cast<size_t>(n_vertices) * per_vertex > words_left) {
    throw InputError(fail + "the file ends at vertex " + str(static_cast<long long>(words_left / per_vertex)) +
                     " of " + str(n_vertices));
  }
  out.vertices.resize(static_cast<Eigen::Index>(n_vertices), 3);
  double x = 0;
  for (Eigen::Index v = 0; v < n_vertices; ++v) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      words.value(Scalar::Float32, x);
      out.vertices(v, k) = x;
    }
    // the rest of the record (its size is checked above): a normal, a colour, texture coordinates
    for (size_t k = 3; k < per_vertex; ++k) words.value(Scalar::Float32, x);
  }
  out.faces.clear();
  out.faces.reserve(std::min<size_t>(static_cast<size_t>(n_faces), kReserveAtMost));
  for (long long f = 0; f < n_faces; ++f) {
    double k = 0;
    if (!words.value(Scalar::Int32, k)) throw InputError(fail + "the file ends at face " + str(f) + " of " + str(n_faces));
    if (k < 3) throw InputError(path + ": face " + str(f) + " has " + str(static_cast<long long>(k)) + " vertices");
    if (static_cast<size_t>(k) > words.left() / 4) throw InputError(fail + "the file ends inside face " + str(f));
    std::vector<int> face(static_cast<size_t>(k));
    for (int& i : face) {
      words.value(Scalar::Int32, x);
      i = static_cast<int>(x);
    }
    out.faces.push_back(std::move(face));
  }
}

}  // namespace

PolygonMesh read_off(const std::string& path, const std::string& text) {
  PolygonMesh out;
  const std::string fail = path + ": not a readable off file: ";
  // Comment and blank lines may precede the header (CGAL's tools write them).
  size_t start = 0;
  int header_line = 1;
  while (start < text.size()) {
    const size_t first = text.find_first_not_of(" \t\r", start);
    if (first == std::string::npos || (text[first] != '#' && text[first] != '\n')) break;
    const size_t next = text.find('\n', start);
    if (next == std::string::npos) break;
    start = next + 1;
    ++header_line;
  }
  const size_t eol = text.find('\n', start);
  std::string header = text.substr(start, eol == std::string::npos ? std::string::npos : eol - start);
  while (!header.empty() && std::isspace(static_cast<unsigned char>(header.front()))) {
    header.erase(0, 1);
    ++start;
  }
  while (!header.empty() && std::isspace(static_cast<unsigned char>(header.back()))) header.pop_back();
  // [ST][C][N][4][n]OFF [BINARY], as OpenMesh accepts it.
  size_t p = 0;
  bool texcoords = false, colours = false, normals = false;
  if (header.compare(p, 2, "ST") == 0) texcoords = true, p += 2;
  if (header.compare(p, 1, "C") == 0) colours = true, p += 1;
  if (header.compare(p, 1, "N") == 0) normals = true, p += 1;
  if (header.compare(p, 1, "4") == 0 || header.compare(p, 1, "n") == 0) {
    throw InputError(fail + "only 3D vertices are supported (header \"" + header + "\")");
  }
  if (header.compare(p, 3, "OFF") != 0) throw InputError(fail + "the first line must be OFF");
  std::string rest = header.substr(p + 3);
  const auto first = rest.find_first_not_of(" \t");
  rest = first == std::string::npos ? "" : rest.substr(first);
  if (rest.rfind("BINARY", 0) == 0) {
    if (eol == std::string::npos) throw InputError(fail + "the file ends after its header");
    read_off_binary(path, text, eol + 1, normals, colours, texcoords, out);
    return out;
  }

  // Counts may follow on the header line itself ("OFF 8 6 0").
  Tokens tokens(text, rest.empty() ? (eol == std::string::npos ? text.size() : eol) : start + p + 3,
                header_line, true);
  std::string token;
  long long counts[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    token.clear();
    const bool got = tokens.next(token);
    if (!got && k == 2) break;  // no edge count at the very end of the file
    if (!got || !parse_long(token, counts[k]) || counts[k] < 0 || counts[k] > INT_MAX) {
      throw InputError(fail + "line " + str(tokens.line()) +
                       ": expected the vertex, face and edge counts, found \"" + token + "\"");
    }
  }
  const long long n_vertices = counts[0], n_faces = counts[1];
  out.vertices.resize(0, 3);
  out.faces.clear();
  std::vector<double> xyz;
  xyz.reserve(3 * std::min<size_t>(static_cast<size_t>(n_vertices), kReserveAtMost));
  for (long long v = 0; v < n_vertices; ++v) {
    for (int k = 0; k < (normals ? 6 : 3); ++k) {
      double x = 0;
      if (!tokens.next(token)) {
        throw InputError(fail + "the file ends at vertex " + str(v) + " of " + str(n_vertices));
      }
      if (!parse_double(token, x)) {
        throw InputError(fail + "line " + str(tokens.line()) + ": vertex " + str(v) +
                         " has \"" + token + "\" where a number belongs");
      }
      if (k < 3) xyz.push_back(x);
    }
    tokens.skip_line();  // colours, texture coordinates
  }
  out.faces.reserve(std::min<size_t>(static_cast<size_t>(n_faces), kReserveAtMost));
  for (long long f = 0; f < n_faces; ++f) {
    long long k = 0;
    if (!tokens.next(token)) throw InputError(fail + "the file ends at face " + str(f) + " of " + str(n_faces));
    const int line = tokens.line();
    if (!parse_long(token, k) || k < 0) {
      throw InputError(fail + "line " + str(line) + ": face " + str(f) + " has \"" + token +
                       "\" where its vertex count belongs");
    }
    if (k < 3) throw InputError(path + ": face " + str(f) + " (line " + str(line) + ") has " + str(k) + " vertices");
    std::vector<int> face;
    face.reserve(std::min<size_t>(static_cast<size_t>(k), kReserveAtMost));
    for (long long i = 0; i < k; ++i) {
      long long v = 0;
      if (!tokens.next(token)) throw InputError(fail + "the file ends inside face " + str(f));
      if (!parse_long(token, v) || v < INT_MIN || v > INT_MAX) {
        throw InputError(fail + "line " + str(tokens.line()) + ": face " + str(f) + " has \"" + token +
                         "\" where a vertex index belongs");
      }
      face.push_back(static_cast<int>(v));
    }
    tokens.skip_line();  // a face colour
    out.faces.push_back(std::move(face));
  }
  out.vertices.resize(static_cast<Eigen::Index>(n_vertices), 3);
  std::copy(xyz.begin(), xyz.end(), out.vertices.data());
  return out;
}

// ---- PLY --------------------------------------------------------------------

namespace {

bool scalar_type(const std::string& name, Scalar& type) {
  static const std::pair<const char*, Scalar> kTypes[] = {
      {"char", Scalar::Int8},      {"int8", Scalar::Int8},     {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},    {"short", Scalar::Int16},   {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16}, {"int", Scalar::Int32},
      {"int32", Scalar::Int32},    {"uint", Scalar::UInt32},   {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32},  {"float32", Scalar::Float32}, {"double", Scalar::Float64},
      {"float64", Scalar::Float64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) {
      type = t;
      return true;
    }
  return false;
}

struct Property {
  std::string name;
  bool list = false;
  Scalar count_type = Scalar::UInt8;  // list only
  Scalar type = Scalar::Float32;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
  int line = 0;
};

}  // namespace

PolygonMesh read_ply(const std::string& path, const std::string& text) {
  const std::string fail = path + ": not a readable ply file: ";
  // ---- header
  size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= text.size()) return false;
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    line.assign(text, pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(text.size(), eol + 1);
    ++line_no;
    return true;
  };
  auto words = [](const std::string& line) {
    std::vector<std::string> w;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const size_t b = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > b) w.push_back(line.substr(b, i - b));
    }
    return w;
  };
  std::string line;
  if (!next_line(line) || words(line) != std::vector<std::string>{"ply"}) {
    throw InputError(fail + "the first line must be ply");
  }
  Encoding encoding = Encoding::Ascii;
  bool have_format = false, ended = false;
  std::vector<Element> elements;
  while (!ended && next_line(line)) {
    const std::vector<std::string> w = words(line);
    const std::string where = "line " + str(line_no) + ": ";
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") throw InputError(fail + where + "unsupported format line");
      if (w[1] == "ascii") encoding = Encoding::Ascii;
      else if (w[1] == "binary_little_endian") encoding = Encoding::Little;
      else if (w[1] == "binary_big_endian") encoding = Encoding::Big;
      else throw InputError(fail + where + "unknown format \"" + w[1] + "\"");
      have_format = true;
    } else if (w[0] == "element") {
      long long count = 0;
      if (w.size() != 3 || !parse_long(w[2], count) || count < 0 || count > INT_MAX) {
        throw InputError(fail + where + "expected \"element NAME COUNT\"");
      }
      elements.push_back({w[1], count, {}, line_no});
    } else if (w[0] == "property") {
      if (elements.empty()) throw InputError(fail + where + "a property before any element");
      Property prop;
      bool ok = false;
      if (w.size() == 5 && w[1] == "list") {
        prop.list = true;
        ok = scalar_type(w[2], prop.count_type) && is_integer(prop.count_type) && scalar_type(w[3], prop.type);
        prop.name = w[4];
      } else if (w.size() == 3) {
        ok = scalar_type(w[1], prop.type);
        prop.name = w[2];
      }
      if (!ok) throw InputError(fail + where + "unsupported property \"" + line + "\"");
      elements.back().properties.push_back(prop);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      throw InputError(fail + where + "unknown header keyword \"" + w[0] + "\"");
    }
  }
  if (!ended) throw InputError(fail + "no end_header line");
  if (!have_format) throw InputError(fail + "no format line");

  // ---- which properties we keep
  PolygonMesh mesh;
  std::vector<double> xyz;
  const Element* vertex_element = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vertex_element) vertex_element = &e;
  }
  if (!vertex_element) throw InputError(fail + "no vertex element");
  int axis_of[3] = {-1, -1, -1};
  for (size_t i = 0; i < vertex_element->properties.size(); ++i) {
    const Property& p = vertex_element->properties[i];
    for (int k = 0; k < 3; ++k)
      if (!p.list && p.name == std::string(1, static_cast<char>('x' + k)) && axis_of[k] < 0) axis_of[k] = static_cast<int>(i);
  }
  if (axis_of[0] < 0 || axis_of[1] < 0 || axis_of[2] < 0) {
    throw InputError(fail + "the vertex element has no x, y and z properties");
  }

  // ---- data
  DataValues data(text, pos, line_no + 1, encoding, fail);
  bool have_faces = false;
  for (const Element& e : elements) {
    const bool is_vertex = &e == vertex_element;
    int index_list = -1;
    if (e.name == "face" && !have_faces) {
      for (size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index")) {
          index_list = static_cast<int>(i);
          break;
        }
      have_faces = index_list >= 0;
    }
    if (is_vertex) xyz.reserve(3 * std::min<size_t>(static_cast<size_t>(e.count), kReserveAtMost));
    if (index_list >= 0) mesh.faces.reserve(std::min<size_t>(static_cast<size_t>(e.count), kReserveAtMost));
    if (e.properties.empty()) continue;  // nothing stored per item
    for (long long item = 0; item < e.count; ++item) {
      double point[3] = {0, 0, 0};
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        auto value = [&](Scalar type) {
          double x = 0;
          if (!data.value(type, x)) {
            throw InputError(fail + "the data ends inside " + e.name + " " + str(item) + " of " + str(e.count));
          }
          return x;
        };
        if (!p.list) {
          const double x = value(p.type);
          for (int k = 0; k < 3; ++k)
            if (is_vertex && axis_of[k] == static_cast<int>(i)) point[k] = x;
          continue;
        }
        const double count = value(p.count_type);
        if (!(count >= 0) || count > static_cast<double>(data.left())) {
          char n[32];
          std::snprintf(n, sizeof n, "%.17g", count);
          throw InputError(fail + e.name + " " + str(item) + " has a list of " + n + " values, more than the file holds");
        }
        const long long n = static_cast<long long>(count);
        std::vector<int> face;
        if (static_cast<int>(i) == index_list) face.reserve(std::min<size_t>(static_cast<size_t>(n), kReserveAtMost));
        for (long long j = 0; j < n; ++j) {
          const double x = value(p.type);
          if (static_cast<int>(i) != index_list) continue;
          if (!(x >= INT_MIN && x <= INT_MAX && x == std::floor(x))) {
            throw InputError(fail + "face " + str(item) + " has vertex index " + std::to_string(x));
          }
          face.push_back(static_cast<int>(x));
        }
        if (static_cast<int>(i) == index_list) {
          if (n < 3) throw InputError(path + ": face " + str(item) + " has " + str(n) + " vertices");
          mesh.faces.push_back(std::move(face));
        }
      }
      if (is_vertex) xyz.insert(xyz.end(), point, point + 3);
    }
  }
  mesh.vertices.resize(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  std::copy(xyz.begin(), xyz.end(), mesh.vertices.data());
  return mesh;
}

// ---- OBJ ------------------------------------------------------------------

PolygonMesh read_obj(const std::string& path, const std::string& text) {
  PolygonMesh mesh;
  std::vector<double> xyz;
  size_t pos = 0;
  int line_no = 0;
  std::vector<std::string> tokens;
  std::vector<int> face_lines;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    ++line_no;
    // tokens of the line up to a comment
    tokens.clear();
    for (size_t i = pos; i < eol;) {
      while (i < eol && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i >= eol || text[i] == '#') break;
      const size_t b = i;
      while (i < eol && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '#') ++i;
      tokens.emplace_back(text, b, i - b);
    }
    pos = eol + 1;
    if (tokens.empty()) continue;
    const std::string where = path + ": line " + str(line_no) + ": ";
    if (tokens[0] == "v") {
      if (tokens.size() < 4) throw InputError(where + "a `v` line needs x, y and z");
      for (int k = 1; k <= 3; ++k) {
        double x = 0;
        if (!parse_double(tokens[k], x)) {
          throw InputError(where + "\"" + tokens[k] + "\" is not a number");
        }
        xyz.push_back(x);
      }
    } else if (tokens[0] == "f") {
      const size_t f = mesh.faces.size();
      const std::string face = path + ": face " + str(static_cast<long long>(f)) + " (line " + str(line_no) + ")";
      const size_t refs = tokens.size() - 1;
      if (refs < 3) throw InputError(face + " has " + str(static_cast<long long>(refs)) + " vertices");
      std::vector<int> vertices;
      vertices.reserve(refs);
      const long long defined = static_cast<long long>(xyz.size() / 3);
      for (size_t i = 1; i < tokens.size(); ++i) {
        // v, v/vt, v//vn or v/vt/vn: only v is used
        const std::string v = tokens[i].substr(0, tokens[i].find('/'));
        long long index = 0;
        if (!parse_long(v, index) || index == 0 || index < INT_MIN || index > INT_MAX) {
          throw InputError(face + " has the unreadable vertex reference \"" + tokens[i] + "\"");
        }
        const long long zero_based = index > 0 ? index - 1 : defined + index;  // negative: relative
        if (zero_based < INT_MIN || zero_based > INT_MAX) {
          throw InputError(face + " has the unreadable vertex reference \"" + tokens[i] + "\"");
        }
        vertices.push_back(static_cast<int>(zero_based));
      }
      for (size_t i = 0; i < vertices.size(); ++i)
        for (size_t j = i + 1; j < vertices.size(); ++j)
          if (vertices[i] == vertices[j]) {
            throw InputError(face + " repeats a vertex: " + str(vertices[i]) + " appears twice");
          }
      mesh.faces.push_back(std::move(vertices));
    }
    // vt, vn, l, o, g, s, usemtl, mtllib, ...: not needed for unwrapping
  }
  mesh.vertices.resize(static_cast<Eigen::Index>(xyz.size() / 3), 3);
  std::copy(xyz.begin(), xyz.end(), mesh.vertices.data());
  return mesh;
}

}  // namespace cuv
