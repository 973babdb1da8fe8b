// Replays saved fuzzer inputs through scene_fuzz.cpp's entry point without libFuzzer: every
// build runs the corpus (and every crash ever found) as a CTest. Arguments: files or
// directories (read recursively; README* and dot files are skipped).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

bool skipped(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.starts_with(".") || name.starts_with("README");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " FILE|DIR...\n";
    return 2;
  }
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg(argv[i]);
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      for (const auto& entry : fs::recursive_directory_iterator(arg, ec))
        if (entry.is_regular_file() && !skipped(entry.path())) inputs.push_back(entry.path());
    } else if (fs::is_regular_file(arg, ec)) {
      inputs.push_back(arg);
    } else {
      std::cerr << arg.string() << ": error: neither a file nor a directory\n";
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  std::size_t bytes = 0;
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      std::cerr << p.string() << ": error: cannot read\n";
      return 2;
    }
    const std::vector<char> data{std::istreambuf_iterator<char>(in),
                                 std::istreambuf_iterator<char>()};
    std::cerr << "replay " << p.string() << "\n";  // the last line names the culprit of a crash
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    bytes += data.size();
  }
  // A replay of nothing proves nothing: an empty corpus is a failure, not a pass.
  if (inputs.empty()) {
    std::cerr << "error: no inputs found\n";
    return 1;
  }
  std::cout << "replayed " << inputs.size() << " inputs, " << bytes << " bytes: no crash\n";
  return 0;
}
