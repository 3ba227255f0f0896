// The `cuv` command line: unwrap a mesh file into an OBJ with per-corner UVs.
//   exit 0  success (faces still flipped: a warning on stderr and in the report)
//   exit 2  bad input or usage (cuv::InputError)
//   exit 3  the solver failed (cuv::SolverError)
//   exit 1  anything unexpected
// A failure prints one line, "cuv: error: <message>" (bad input: one more
// for each further fault the same solve found), and never leaves a partial
// output file behind.

#include "cuv/errors.h"
#include "cuv/io/constraint_file.h"
#include "cuv/io/constraints_json.h"
#include "cuv/io/mesh_file.h"
#include "cuv/io/report_file.h"
#include "cuv/parallel.h"
#include "cuv/timer.h"
#include "cuv/triangulate.h"
#include "cuv/unwrap.h"

#include <sys/resource.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <exception>
#include <regex>
#include <string>
#include <vector>

namespace {

constexpr const char* kUsage =
    "usage: cuv unwrap INPUT.(obj|off|ply) [--constraints CASE.json] -o OUT.obj [--report R.json]\n"
    "       cuv --help\n"
    "\n"
    "Unwraps INPUT (polygons are triangulated for the solver) and writes OUT.obj:\n"
    "the input's vertices in order, one `vt` per face corner and every input face\n"
    "in order. CASE.json holds seams, constraints and options (0-based indices).\n"
    "R.json receives the report: islands, flipped_faces, iterations, constraints,\n"
    "distortion, timings.\n"
    "\n"
    "exit status: 0 success (remaining flipped faces are a warning), 2 bad input\n"
    "or usage, 3 solver failure, 1 unexpected error.\n";

struct Arguments {
  bool help = false;
  std::string input, constraints, output, report;
};

bool ends_with_obj(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

// Bad usage is bad input: InputError, exit 2.
Arguments parse_arguments(const std::vector<std::string>& args) {
  Arguments out;
  if (args.empty()) throw cuv::InputError("missing command (see cuv --help)");
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    out.help = true;
    return out;
  }
  if (args[0] != "unwrap") {
    throw cuv::InputError("unknown command \"" + args[0] + "\" (see cuv --help)");
  }
  for (size_t i = 1; i < args.size(); ++i) {
    std::string arg = args[i], value;
    const bool is_option = arg.size() > 1 && arg[0] == '-';
    const auto eq = arg.find('=');
    if (is_option && arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);  // --report=R.json
      arg = arg.substr(0, eq);
    }
    if (arg == "--help" || arg == "-h") {
      out.help = true;
      return out;
    }
    std::string* target = nullptr;
    if (arg == "-o" || arg == "--output") target = &out.output;
    else if (arg == "--constraints") target = &out.constraints;
    else if (arg == "--report") target = &out.report;
    else if (is_option) throw cuv::InputError("unknown option " + arg + " (see cuv --help)");
    else if (!out.input.empty()) throw cuv::InputError("more than one input file: " + arg);
    else {
      out.input = arg;
      continue;
    }
    if (eq == std::string::npos) {
      if (i + 1 >= args.size()) throw cuv::InputError("option " + arg + " needs a value");
      value = args[++i];
    }
    if (value.empty()) throw cuv::InputError("option " + arg + " needs a value");
    if (!target->empty()) throw cuv::InputError("option " + arg + " given twice");
    *target = value;
  }
  if (out.input.empty()) throw cuv::InputError("missing INPUT mesh (see cuv --help)");
  if (out.output.empty()) throw cuv::InputError("missing -o OUT.obj (see cuv --help)");
  if (!ends_with_obj(out.output)) throw cuv::InputError("-o " + out.output + ": must be an .obj file");
  if (out.output == out.report) throw cuv::InputError("-o and --report name the same file");
  return out;
}

// The solver numbers faces by triangle. For a polygon input, "face 17"
// becomes "face 8 (triangle 17)" so the message points into the input file.
std::string in_input_terms(const std::string& message, const cuv::Triangulation& tri) {
  const int n = static_cast<int>(tri.face_of_triangle.size());
  bool polygons = false;
  for (int t = 0; t < n && !polygons; ++t) polygons = tri.face_of_triangle[t] != t;
  if (!polygons) return message;
  auto name = [&](const std::string& digits) {
    if (digits.size() > 9) return digits;  // not a triangle index; also keeps stoi in range
    const int t = std::stoi(digits);
    if (t >= n) return digits;
    return std::to_string(tri.face_of_triangle[t]) + " (triangle " + digits + ")";
  };
  // A face word followed by a list of numbers: "face 3", "faces 3 and 4", "faces: 1, 2".
  static const std::regex list(R"(\b(faces?(?:\(s\))?[^0-9]{0,20}?)((?:\d+)(?:(?:, | and )\d+)*))");
  static const std::regex number(R"(\d+)");
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), list), end; it != end; ++it) {
    const auto& m = *it;
    out.append(last, m[2].first);
    const std::string numbers = m[2].str();
    auto pos = numbers.cbegin();
    for (std::sregex_iterator d(numbers.begin(), numbers.end(), number); d != end; ++d) {
      out.append(pos, (*d)[0].first);
      out += name((*d).str());
      pos = (*d)[0].second;
    }
    out.append(pos, numbers.cend());
    last = m[2].second;
  }
  out.append(last, message.cend());
  return out;
}

int run(const Arguments& args) {
  auto start = std::chrono::steady_clock::now();
  const cuv::PolygonMesh mesh = cuv::read_mesh(args.input);
  const cuv::CaseFile case_file =
      args.constraints.empty() ? cuv::CaseFile{} : cuv::read_case_file(args.constraints);
  cuv::Triangulation tri;
  try {
    tri = cuv::triangulate(mesh);
  } catch (const cuv::InputError& e) {
    throw cuv::InputError(args.input + ": " + e.what());
  }
  std::vector<cuv::Constraint> constraints = cuv::constraints_from_json(case_file.constraints);
  for (size_t i = 0; i < constraints.size(); ++i) {  // regions name input faces; the solver sees triangles
    cuv::Constraint& c = constraints[i];
    if (c.type != cuv::ConstraintType::Region) continue;
    try {
      c.faces = cuv::triangles_of_faces(tri, c.faces);
    } catch (const cuv::InputError& e) {
      throw cuv::InputError(cuv::describe_constraint(static_cast<int>(i), c) + ": " + e.what());
    }
  }
  const double read_seconds = cuv::seconds_since(start);

  cuv::Result result;
  try {
    cuv::MeshInput input;
    input.vertices = mesh.vertices;
    input.triangles = tri.triangles;
    input.seams = case_file.seams;
    input.constraints = std::move(constraints);
    result = cuv::unwrap(input, case_file.options);
  } catch (const cuv::InputError& e) {
    cuv::InputError error(in_input_terms(e.what(), tri));
    for (const std::string& other : e.also) error.also.push_back(in_input_terms(other, tri));
    throw error;
  } catch (const cuv::SolverError& e) {
    throw cuv::SolverError(in_input_terms(e.what(), tri));
  }

  start = std::chrono::steady_clock::now();
  const int faces = static_cast<int>(mesh.faces.size());
  cuv::write_obj(args.output, mesh,
                 cuv::polygon_corner_uv(tri, result.uv, cuv::corner_count(mesh)));
  nlohmann::json report = cuv::report_json(result, tri, faces, static_cast<int>(mesh.vertices.rows()));
  report["timings"]["read"] = read_seconds;
  // The report's own write comes after this figure; it is small next to the OBJ.
  report["timings"]["write"] = cuv::seconds_since(start);
  // Finer figures for the benchmark, outside `timings` (whose stages add up
  // to the run): the solver's profile, each re-weighting solve, peak memory.
  nlohmann::json profile = nlohmann::json::object();
  for (const auto& [key, value] : result.profile) profile[key] = value;
  profile["step2_iterations"] = result.step2_iterations;
  report["profile"] = profile;
  struct rusage usage {};
  if (getrusage(RUSAGE_SELF, &usage) == 0) report["peak_memory_mb"] = usage.ru_maxrss / 1024.0;
  if (!args.report.empty()) {
    try {
      cuv::write_report(args.report, report);
    } catch (...) {
      std::remove(args.output.c_str());  // all outputs or none
      throw;
    }
  }
  const auto& flipped = report["flipped_faces"];
  if (!flipped.empty()) {
    std::fprintf(stderr, "cuv: warning: %zu of %d faces still flipped after %d iteration(s)%s\n",
                 flipped.size(), faces, result.iterations,
                 args.report.empty() ? "" : " (listed in the report)");
  }
  return 0;
}

// One line, whatever the message contains.
int fail(int status, std::string message) {
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::fprintf(stderr, "cuv: error: %s\n", message.c_str());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  cuv::stop_blas_thread_pool();  // (parallel.h: its idle threads spin through a small unwrap)
  try {
    const Arguments args = parse_arguments(std::vector<std::string>(argv + 1, argv + argc));
    if (args.help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    return run(args);
  } catch (const cuv::InputError& e) {
    const int status = fail(2, e.what());
    for (const std::string& other : e.also) fail(2, other);  // a line each: the same pass found them
    return status;
  } catch (const cuv::SolverError& e) {
    return fail(3, e.what());
  } catch (const std::exception& e) {
    return fail(1, std::string("unexpected error: ") + e.what());
  } catch (...) {
    return fail(1, "unexpected error");
  }
}
