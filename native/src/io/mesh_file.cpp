#include "cuv/io/mesh_file.h"

#include "cuv/errors.h"
#include "cuv/io/mesh_readers.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cuv {
namespace {

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_face_indices(const std::string& path, size_t n_points, const std::vector<std::vector<int>>& faces) {
  const long n = static_cast<long>(n_points);
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int v : faces[f]) {
      if (v < 0 || v >= n) {
        throw InputError(path + ": face " + std::to_string(f) + " refers to vertex " +
                         std::to_string(v) + ", but the file has " + std::to_string(n) +
                         " vertices (indices are 0-based)");
      }
    }
  }
}

// Buffered OBJ text. Numbers by std::to_chars's shortest form that reads
// back to the same double: exact, like "%.17g", and shorter and faster
// than it (a 1M-face grid's OBJ: 202 -> 188 MB; the CLI's write stage,
// the report with it, 0.72 -> 0.50 s).
class ObjText {
 public:
  explicit ObjText(std::FILE* out) : out_(out) { buffer_.reserve(kFlushAt + 256); }
  ~ObjText() { flush(); }
  ObjText(const ObjText&) = delete;
  ObjText& operator=(const ObjText&) = delete;

  void put(const char* keyword) { buffer_ += keyword; }
  void put_number(double x) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, x).ptr;
    buffer_ += ' ';
    buffer_.append(text, end);
  }
  void put_corner(int v, long vt) {
    char text[48];
    char* end = std::to_chars(text, text + 20, v).ptr;
    *end++ = '/';
    end = std::to_chars(end, text + sizeof text, vt).ptr;
    buffer_ += ' ';
    buffer_.append(text, end);
  }
  void end_line() {
    buffer_ += '\n';
    if (buffer_.size() >= kFlushAt) flush();
  }

 private:
  static constexpr size_t kFlushAt = 1 << 16;
  void flush() {
    std::fwrite(buffer_.data(), 1, buffer_.size(), out_);  // errors: ferror() in the caller
    buffer_.clear();
  }
  std::FILE* out_;
  std::string buffer_;
};

}  // namespace

PolygonMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != "obj" && ext != "off" && ext != "ply") {
    throw InputError(path + ": unknown mesh format \"" + (ext.empty() ? "" : "." + ext) +
                     "\" (expected .obj, .off or .ply)");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
    struct stat info;
    if (stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
      throw InputError(path + ": is a directory");
    }
  }

  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) throw InputError(path + ": cannot read file (" + std::strerror(errno) + ")");
    text = buffer.str();
  }
  PolygonMesh mesh = ext == "ply" ? read_ply(path, text) : ext == "obj" ? read_obj(path, text) : read_off(path, text);
  if (mesh.faces.empty()) throw InputError(path + ": the file has no faces");
  check_face_indices(path, static_cast<size_t>(mesh.vertices.rows()), mesh.faces);
  return mesh;
}

int corner_count(const PolygonMesh& mesh) {
  size_t n = 0;
  for (const auto& face : mesh.faces) n += face.size();
  return static_cast<int>(n);
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::FILE*)>& write) {
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = mkstemp(&tmp[0]);
  if (fd < 0) throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
  // mkstemp creates 0600; give the result the permissions a plain fopen would.
  const mode_t mask = umask(0);
  umask(mask);
  (void)fchmod(fd, 0666 & ~mask);

  std::FILE* file = fdopen(fd, "w");
  if (!file) {
    const int err = errno;
    close(fd);
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write (" + std::strerror(err) + ")");
  }
  try {
    write(file);
    errno = 0;
    const bool ok = std::fflush(file) == 0 && !std::ferror(file) && fsync(fileno(file)) == 0;
    const int err = errno;
    if (std::fclose(file) != 0 || !ok) {
      file = nullptr;
      throw InputError(path + ": cannot write (" + std::strerror(err ? err : EIO) + ")");
    }
    file = nullptr;
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
      throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
    }
  } catch (...) {
    if (file) std::fclose(file);
    std::remove(tmp.c_str());
    throw;
  }
}

void write_obj(const std::string& path, const PolygonMesh& mesh, const MatX2d& corner_uv) {
  const int corners = corner_count(mesh);
  if (corner_uv.rows() != corners) {
    throw InputError(path + ": " + std::to_string(corner_uv.rows()) + " corner UVs for " +
                     std::to_string(corners) + " polygon corners");
  }
  write_file_atomically(path, [&](std::FILE* out) {
    ObjText text(out);
    for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
      text.put("v");
      for (int k = 0; k < 3; ++k) text.put_number(mesh.vertices(i, k));
      text.end_line();
    }
    for (Eigen::Index c = 0; c < corner_uv.rows(); ++c) {
      text.put("vt");
      text.put_number(corner_uv(c, 0));
      text.put_number(corner_uv(c, 1));
      text.end_line();
    }
    long vt = 1;  // OBJ indices are 1-based
    for (const auto& face : mesh.faces) {
      text.put("f");
      for (int v : face) text.put_corner(v + 1, vt++);
      text.end_line();
    }
  });
}

}  // namespace cuv
