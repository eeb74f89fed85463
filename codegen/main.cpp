// wbc-codegen: URDF -> fixed-size C++ model of a quadruped (host tool).
//
//   wbc-codegen --urdf robots/hyq/hyq.urdf --name hyq [--feet LF,RF,LH,RH]
//               [--out DIR] [--summary] [--strict]
//
// Exit codes: 0 ok, 1 bad input (one message on stderr), 2 usage error,
// 3 cannot write output.
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>

#include "generate.hpp"
#include "quadruped_model.hpp"

namespace {

constexpr const char* kUsage =
    "usage: wbc-codegen --urdf FILE --name NAME [--feet LF,RF,LH,RH] [--out DIR]\n"
    "                   [--summary] [--strict]\n"
    "\n"
    "Reads a quadruped URDF (4 legs x HAA, HFE, KFE revolute joints, floating base =\n"
    "root link) and writes DIR/wbc_model_NAME.hpp and DIR/wbc_model_NAME.cpp: a\n"
    "fixed-size, allocation-free, fully unrolled model (kinematics, Jacobians,\n"
    "Jdot*v, M, h, g) in namespace wbc::gen::NAME for firmware/model/robot_model.hpp.\n"
    "\n"
    "  --urdf FILE     input URDF\n"
    "  --name NAME     C++ identifier used in file and namespace names\n"
    "  --feet A,B,C,D  foot links in the order LF,RF,LH,RH (default: the 4 leaf\n"
    "                  links below actuated joints, ordered by hip position)\n"
    "  --out DIR       output directory (must exist); nothing is written without it\n"
    "  --summary       print a human-readable summary of the model to stdout\n"
    "  --strict        treat warnings (e.g. triangle-inequality violations) as errors\n"
    "  --help          this text\n"
    "\n"
    "Joint types: revolute; continuous (as revolute without position limits);\n"
    "fixed (merged into the parent body). prismatic, planar and floating are\n"
    "rejected. Exit status: 0 ok, 1 bad input, 2 usage, 3 cannot write output.\n";

int usageError(const std::string& msg) {
  std::cerr << "wbc-codegen: " << msg << "\n" << kUsage;
  return 2;
}

bool validName(const std::string& n) {
  if (n.empty() || !(std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_')) return false;
  for (char c : n) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

/// Writes both files next to their targets first, then renames them into
/// place, so a failure never leaves a half-written model behind.
bool writeAtomically(const std::filesystem::path& dir, const std::string& name,
                     const wbc::codegen::GeneratedFiles& files, std::string& err) {
  namespace fs = std::filesystem;
  const fs::path hdr = dir / ("wbc_model_" + name + ".hpp");
  const fs::path src = dir / ("wbc_model_" + name + ".cpp");
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const fs::path hdr_tmp = hdr.string() + suffix, src_tmp = src.string() + suffix;
  auto write = [&](const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    return static_cast<bool>(f);
  };
  std::error_code ec;
  if (!write(hdr_tmp, files.header) || !write(src_tmp, files.source)) {
    fs::remove(hdr_tmp, ec);
    fs::remove(src_tmp, ec);
    err = "cannot write into " + dir.string();
    return false;
  }
  for (const auto& [tmp, dst] : {std::pair{hdr_tmp, hdr}, std::pair{src_tmp, src}}) {
    fs::rename(tmp, dst, ec);
    if (ec) {
      fs::remove(hdr_tmp, ec);
      fs::remove(src_tmp, ec);
      err = "cannot rename into " + dst.string();
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf, name, feet, out;
  bool summary = false, strict = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--urdf") {
      if (!value(urdf)) return usageError("--urdf needs a file");
    } else if (a == "--name") {
      if (!value(name)) return usageError("--name needs a value");
    } else if (a == "--feet") {
      if (!value(feet)) return usageError("--feet needs LF,RF,LH,RH");
    } else if (a == "--out") {
      if (!value(out)) return usageError("--out needs a directory");
    } else if (a == "--summary") {
      summary = true;
    } else if (a == "--strict") {
      strict = true;
    } else {
      return usageError("unknown argument '" + a + "'");
    }
  }
  if (urdf.empty()) return usageError("--urdf is required");
  if (name.empty()) return usageError("--name is required");
  if (!validName(name)) return usageError("--name '" + name + "' is not a C++ identifier");
  if (out.empty() && !summary) return usageError("nothing to do: give --out DIR and/or --summary");

  wbc::codegen::LoadOptions opt;
  opt.strict = strict;
  if (!feet.empty()) {
    size_t start = 0;
    for (size_t k = 0; k < 4; ++k) {
      const size_t comma = feet.find(',', start);
      const bool last = k == 3;
      if (last != (comma == std::string::npos))
        return usageError("--feet needs exactly 4 comma-separated links");
      opt.feet[k] = feet.substr(start, last ? std::string::npos : comma - start);
      if (opt.feet[k].empty()) return usageError("--feet has an empty link name");
      start = comma + 1;
    }
  }

  try {
    const wbc::codegen::QuadrupedModel model = wbc::codegen::loadQuadruped(urdf, opt);
    for (const std::string& w : model.warnings) std::cerr << "wbc-codegen: " << w << "\n";
    // Generate before writing anything: a failed self-check leaves no output.
    const wbc::codegen::GeneratedFiles files = wbc::codegen::generateModel(model, name);
    if (summary) std::cout << wbc::codegen::summarize(model, name);
    if (!out.empty()) {
      if (!std::filesystem::is_directory(out)) {
        std::cerr << "wbc-codegen: error: output directory '" << out << "' does not exist\n";
        return 3;
      }
      std::string err;
      if (!writeAtomically(out, name, files, err)) {
        std::cerr << "wbc-codegen: error: " << err << "\n";
        return 3;
      }
    }
  } catch (const wbc::codegen::ModelError& e) {
    std::cerr << "wbc-codegen: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
