// lightlab: the OpenGL fixed-function lighting model, demonstrated and verified.
#include "common.h"
#include "process.h"

#include <CLI/CLI.hpp>

#include "scene/load.h"

#include <cstdlib>
#include <iostream>
#include <new>
#include <string_view>

namespace {

// The options `sub` knows, as written on a command line ("--out", "-o").
std::vector<std::string> optionNames(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

bool isNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && end != s.c_str() && *end == '\0';
}

// For an argument the command does not know: "unknown option '--outt' (did you mean '--out'?)".
// Empty when every option on the line is known to the command that was named.
std::string unknownOptions(const std::vector<std::pair<CLI::App*, lightlab::app::Runner>>& commands,
                           int argc, char** argv) {
  const CLI::App* sub = nullptr;
  int first = 1;
  for (; first < argc && !sub; ++first)
    for (const auto& c : commands)
      if (c.first->get_name() == argv[first]) sub = c.first;
  if (!sub) return "";
  const std::vector<std::string> names = optionNames(*sub);
  std::vector<std::string_view> known(names.begin(), names.end());
  std::string out;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-' || isNumber(arg)) continue;
    if (const auto eq = arg.find('='); eq != std::string::npos) arg.resize(eq);
    if (arg == "--help" || arg == "-h") continue;
    bool found = false;
    for (const auto& n : names) found = found || n == arg;
    if (found) continue;
    out += "lightlab " + sub->get_name() + ": error: unknown option '" + arg + "'";
    if (const auto near = lightlab::scene::closestName(arg, known))
      out += " (did you mean '" + std::string(*near) + "'?)";
    out += "\n";
  }
  if (!out.empty()) out += "(lightlab " + sub->get_name() + " --help lists its options)\n";
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lightlab::app;
  installSignalCleanup(argc, argv);
  CLI::App app{
      "lightlab: genuine OpenGL fixed-function lighting (OSMesa) against a CPU reimplementation "
      "of GL 2.1 §2.14.1, pixel by pixel.\nScenes are TOML files or built-in gallery names "
      "(lightlab gallery --list)."};
  app.set_version_flag("--version", versionString());
  app.require_subcommand(1);
  app.fallthrough();

  std::vector<std::pair<CLI::App*, Runner>> commands;
  auto add = [&](const char* name, const char* description, Runner (*adder)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, description);
    commands.emplace_back(sub, adder(*sub));
  };
  add("report", "the main job: gallery, conformance, study and stability in one HTML report",
      addReport);
  add("render", "render one image (GL or the reference) to .png (8-bit) or .exr (float)",
      addRender);
  add("trace", "print the genuine GL calls of a scene as a standalone C program (OSMesa)",
      addTrace);
  add("gallery", "render every built-in scene to PNG and EXR, with an index.html contact sheet",
      addGallery);
  add("compare", "GL against the reference, pixel by pixel: images, heatmaps, JSON, PASS/FAIL",
      addCompare);
  add("conform", "compare over the gallery (or the given scenes): HTML and JSON report",
      addConform);
  add("window", "the interactive window: the picture and its GL calls, every value live",
      addWindow);
  add("inspect", "every lighting term at one pixel, in float and long double", addInspect);
  add("study", "error against run time: renderers, precisions, shading methods", addStudy);
  add("stability", "the stiff and extreme cases: GL and the reference against __float128",
      addStability);
  add("check", "validate scene files without any GL", addCheck);
  add("info", "GL renderers found, versions, backends and libraries", addInfo);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // An option the command does not know comes first, whatever else is wrong with the line
    // (CLI11 reports a missing required argument before an unexpected one).
    if (!dynamic_cast<const CLI::CallForHelp*>(&e) &&
        !dynamic_cast<const CLI::CallForAllHelp*>(&e) &&
        !dynamic_cast<const CLI::CallForVersion*>(&e)) {
      const std::string unknown = unknownOptions(commands, argc, argv);
      if (!unknown.empty()) {
        std::cerr << unknown;
        return kExitBadInput;
      }
    }
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (auto& [sub, run] : commands) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const std::bad_alloc&) {
      // An allocation the estimates did not foresee (verify/memory.h's checkMemory covers images).
      std::cerr << "lightlab " << sub->get_name()
                << ": error: out of memory (std::bad_alloc); a smaller --size or fewer --threads "
                   "may fit\n";
      return kExitEnvironment;
    }
  }
  return kExitBadInput;
}
