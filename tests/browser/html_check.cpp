// Opens an HTML file in headless Chromium through the DevTools protocol (--remote-debugging-pipe:
// JSON messages ending in '\0' on fds 3 and 4) and checks that it loads cleanly: every <img>
// decoded (naturalWidth > 0), no console error, no uncaught exception, no failed request, and
// every link to a local file pointing to one that exists. Optionally keeps a full-page
// screenshot. Any HTML file: the gallery's index.html, the conform and report pages.
//   html_check [--chromium PATH] [--screenshot OUT.png | --screenshot-dir DIR] FILE.html...
// Exit: 0 clean; 1 a problem (each one printed); 2 usage; 3 Chromium could not be run;
// 77 no Chromium at all (CTest: skipped).
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kExitClean = 0, kExitProblem = 1, kExitUsage = 2, kExitEnvironment = 3,
              kExitSkip = 77;

struct Options {
  std::string chromium = "/usr/bin/chromium";
  std::string screenshot;     // one page: its screenshot
  std::string screenshotDir;  // several: DIR/<folder>-<stem>.png each
  std::vector<std::string> files;
  int timeoutSeconds = 60;
  int width = 1280;
};

// Thrown when the browser cannot be driven (not a problem of the page).
struct BrowserFailure {
  std::string what;
};

std::string percentDecode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string percentEncodePath(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::strchr("/-_.~", c)) {
      out += static_cast<char>(c);
    } else {
      char buffer[4];
      std::snprintf(buffer, sizeof buffer, "%%%02X", c);
      out += buffer;
    }
  }
  return out;
}

std::vector<unsigned char> base64Decode(const std::string& text) {
  std::vector<unsigned char> out;
  unsigned value = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      continue;  // '=' padding, whitespace
    value = (value << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((value >> bits) & 0xff));
    }
  }
  return out;
}

// A Chromium child process and its protocol pipe.
class Browser {
 public:
  Browser(const Options& options, const fs::path& profile) : profile_(profile) {
    int toBrowser[2], fromBrowser[2];
    if (::pipe2(toBrowser, O_CLOEXEC) != 0 || ::pipe2(fromBrowser, O_CLOEXEC) != 0)
      throw BrowserFailure{"pipe: " + std::string(std::strerror(errno))};
    const std::string log = (profile / "chromium.log").string();
    const std::string userDataDir = "--user-data-dir=" + (profile / "data").string();
    const std::string windowSize = "--window-size=" + std::to_string(options.width) + ",900";
    std::vector<std::string> args = {options.chromium,
                                     "--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--disable-quic",
                                     "--no-first-run",
                                     "--disable-background-networking",
                                     "--disable-component-update",
                                     "--disable-sync",
                                     "--disable-extensions",
                                     "--hide-scrollbars",
                                     userDataDir,
                                     windowSize,
                                     "--remote-debugging-pipe",
                                     "about:blank"};
    pid_ = ::fork();
    if (pid_ < 0) throw BrowserFailure{"fork: " + std::string(std::strerror(errno))};
    if (pid_ == 0) {
      ::setpgid(0, 0);  // its helpers (zygote, renderers) share the group: killed together
      // fds 3 and 4 are the protocol's; move the pipe ends above them first.
      const int in = ::fcntl(toBrowser[0], F_DUPFD, 10), out = ::fcntl(fromBrowser[1], F_DUPFD, 10);
      ::dup2(in, 3);
      ::dup2(out, 4);
      const int logFd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (logFd >= 0) {
        ::dup2(logFd, 1);
        ::dup2(logFd, 2);
      }
      ::setenv("HOME", profile.c_str(), 1);  // nothing written to the user's home
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      std::fprintf(stderr, "exec %s: %s\n", argv[0], std::strerror(errno));
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
    ::close(toBrowser[0]);
    ::close(fromBrowser[1]);
    write_ = toBrowser[1];
    read_ = fromBrowser[0];
    ::signal(SIGPIPE, SIG_IGN);  // a browser that died is an error from write(), not a signal
  }

  ~Browser() {
    if (write_ >= 0) ::close(write_);
    if (read_ >= 0) ::close(read_);
    // Browser.close was asked for; whatever is left of the group goes now.
    int status = 0;
    for (int i = 0; i < 50 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) ::usleep(100'000);
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, &status, WNOHANG);
  }
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  std::string logTail() const {
    std::ifstream in(profile_ / "chromium.log");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::string tail;
    for (std::size_t i = lines.size() > 15 ? lines.size() - 15 : 0; i < lines.size(); ++i)
      tail += "  " + lines[i] + "\n";
    return tail;
  }

  // Sends a command and waits for its answer; events that arrive meanwhile are queued.
  json call(const std::string& method, json params = json::object(),
            const std::string& session = {}) {
    const int id = ++lastId_;
    json message = {{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (!session.empty()) message["sessionId"] = session;
    std::string text = message.dump();
    text.push_back('\0');
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(write_, text.data() + done, text.size() - done);
      if (n <= 0) throw BrowserFailure{"the browser closed its pipe (" + method + ")"};
      done += std::size_t(n);
    }
    for (;;) {
      std::optional<json> answer = next(deadline_);
      if (!answer) throw BrowserFailure{method + ": no answer from the browser in time"};
      json& reply = *answer;
      if (reply.contains("id") && reply["id"] == id) {
        if (reply.contains("error"))
          throw BrowserFailure{method + ": " + reply["error"].value("message", "error")};
        return reply.value("result", json::object());
      }
      events_.push_back(std::move(reply));
    }
  }

  // The next event (queued first), or nullopt at the deadline.
  std::optional<json> event(Clock::time_point until) {
    if (!events_.empty()) {
      json e = std::move(events_.front());
      events_.erase(events_.begin());
      return e;
    }
    return next(until);
  }

  void setDeadline(Clock::time_point deadline) { deadline_ = deadline; }

 private:
  // The next message, or nullopt at the deadline; a browser that exits is a failure.
  std::optional<json> next(Clock::time_point until) {
    for (;;) {
      const std::size_t end = buffer_.find('\0');
      if (end != std::string::npos) {
        json message = json::parse(buffer_.substr(0, end), nullptr, false);
        buffer_.erase(0, end + 1);
        if (message.is_discarded()) throw BrowserFailure{"unparsable message from the browser"};
        return message;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0) return std::nullopt;
      pollfd p{read_, POLLIN, 0};
      const int ready = ::poll(&p, 1, int(std::min<long long>(left, 1000)));
      if (ready < 0 && errno != EINTR)
        throw BrowserFailure{"poll: " + std::string(std::strerror(errno))};
      if (ready <= 0) continue;
      char chunk[65536];
      const ssize_t n = ::read(read_, chunk, sizeof chunk);
      if (n <= 0) throw BrowserFailure{"the browser exited"};
      buffer_.append(chunk, std::size_t(n));
    }
  }

  fs::path profile_;
  pid_t pid_ = -1;
  int write_ = -1, read_ = -1;
  int lastId_ = 0;
  std::string buffer_;
  std::vector<json> events_;
  Clock::time_point deadline_ = Clock::now() + std::chrono::seconds(60);
};

std::string describeArgs(const json& args) {
  std::string text;
  for (const auto& a : args) {
    if (!text.empty()) text += " ";
    if (a.contains("value") && a["value"].is_string())
      text += a["value"].get<std::string>();
    else if (a.contains("value"))
      text += a["value"].dump();
    else
      text += a.value("description", a.value("type", "?"));
  }
  return text;
}

// Problems the page's events show (console errors, exceptions, failed requests).
class EventLog {
 public:
  void take(const json& e) {
    const std::string method = e.value("method", "");
    const json& p = e.contains("params") ? e["params"] : json::object();
    if (method == "Page.loadEventFired") {
      loaded = true;
    } else if (method == "Runtime.consoleAPICalled") {
      const std::string type = p.value("type", "");
      if (type == "error" || type == "assert")
        problems.push_back("console." + type + ": " + describeArgs(p.value("args", json::array())));
    } else if (method == "Runtime.exceptionThrown") {
      const json& d = p["exceptionDetails"];
      std::string text = d.value("text", "exception");
      if (d.contains("exception")) text += " " + d["exception"].value("description", "");
      problems.push_back("uncaught exception: " + text + " (" + d.value("url", "") + ":" +
                         std::to_string(d.value("lineNumber", -1) + 1) + ")");
    } else if (method == "Log.entryAdded") {
      const json& entry = p["entry"];
      if (entry.value("level", "") == "error")
        problems.push_back("console (" + entry.value("source", "") +
                           "): " + entry.value("text", "") + " " + entry.value("url", ""));
    } else if (method == "Network.requestWillBeSent") {
      urls[p.value("requestId", "")] = p["request"].value("url", "");
    } else if (method == "Network.loadingFailed") {
      if (!p.value("canceled", false))
        problems.push_back("request failed: " + urls[p.value("requestId", "")] + " (" +
                           p.value("errorText", "") + ")");
    } else if (method == "Network.responseReceived") {
      const int status = p["response"].value("status", 0);
      if (status >= 400)
        problems.push_back("HTTP " + std::to_string(status) + ": " +
                           p["response"].value("url", ""));
    }
  }
  bool loaded = false;
  std::vector<std::string> problems;

 private:
  std::map<std::string, std::string> urls;
};

bool writeAtomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out.flush()) {
      std::remove(tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) std::remove(tmp.c_str());
  return !ec;
}

// Loads one page in a fresh tab and lists its problems; keeps a screenshot if asked.
std::vector<std::string> checkPage(Browser& browser, const fs::path& file,
                                   const std::string& screenshot, const Options& options) {
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::seconds(options.timeoutSeconds);
  browser.setDeadline(deadline);
  const std::string target =
      browser.call("Target.createTarget", {{"url", "about:blank"}})["targetId"];
  const std::string session =
      browser.call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}})["sessionId"];
  for (const char* domain : {"Page.enable", "Runtime.enable", "Log.enable", "Network.enable"})
    browser.call(domain, json::object(), session);
  auto setHeight = [&](int height) {
    browser.call(
        "Emulation.setDeviceMetricsOverride",
        {{"width", options.width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}},
        session);
  };
  setHeight(900);
  EventLog log;
  const std::string url = "file://" + percentEncodePath(file.string());
  const json navigated = browser.call("Page.navigate", {{"url", url}}, session);
  const bool navigationFailed = navigated.contains("errorText");
  if (navigationFailed)
    log.problems.push_back("navigation failed: " + navigated["errorText"].get<std::string>());
  // Every image and script of the page has loaded (or failed) when the load event fires.
  while (!log.loaded && !navigationFailed) {
    auto e = browser.event(deadline);
    if (!e) break;
    if (e->value("sessionId", "") == session) log.take(*e);
  }
  if (!log.loaded && !navigationFailed)
    log.problems.push_back("the load event did not fire within " +
                           std::to_string(options.timeoutSeconds) + " s");
  // Late errors (timers, images decoded after load) have half a second to show.
  const auto settle = Clock::now() + std::chrono::milliseconds(500);
  while (auto e = browser.event(settle))
    if (e->value("sessionId", "") == session) log.take(*e);

  const char* inspect = R"js(JSON.stringify({
    images: Array.from(document.images).map(i => ({src: i.currentSrc || i.src,
      complete: i.complete, width: i.naturalWidth, height: i.naturalHeight})),
    links: Array.from(document.querySelectorAll('a[href]')).map(a => a.href),
    height: Math.max(document.documentElement.scrollHeight,
                     document.body ? document.body.scrollHeight : 0)}))js";
  const json evaluated =
      browser.call("Runtime.evaluate", {{"expression", inspect}, {"returnByValue", true}}, session);
  const json page = json::parse(evaluated["result"].value("value", "{}"), nullptr, false);
  if (page.is_discarded() || !page.contains("images"))
    throw BrowserFailure{"cannot inspect " + file.string()};
  std::size_t images = 0, links = 0;
  for (const auto& img : page["images"]) {
    ++images;
    if (!img.value("complete", false) || img.value("width", 0) == 0)
      log.problems.push_back("image not loaded: " + img.value("src", "?"));
  }
  for (const auto& a : page["links"]) {
    const std::string href = a.get<std::string>();
    if (!href.starts_with("file://")) continue;  // no network here: only local files
    ++links;
    std::string path = href.substr(7);
    path = path.substr(0, path.find_first_of("#?"));
    if (!fs::exists(percentDecode(path))) log.problems.push_back("broken link: " + href);
  }
  if (!screenshot.empty()) {
    const int height = std::max(1, std::min(page.value("height", 900), 16384));
    setHeight(height);
    const json shot = browser.call("Page.captureScreenshot", {{"format", "png"}}, session);
    const auto png = base64Decode(shot.value("data", ""));
    if (png.size() < 8 || !writeAtomic(screenshot, png))
      throw BrowserFailure{"cannot write the screenshot " + screenshot};
    std::cout << "screenshot: " << screenshot << " (" << options.width << " x " << height << ", "
              << png.size() << " bytes)\n";
  }
  browser.call("Target.closeTarget", {{"targetId", target}});
  for (const auto& p : log.problems) std::cout << file.string() << ": " << p << "\n";
  std::cout << file.string() << ": " << images << " images, " << links << " local links, "
            << log.problems.size() << " problems ("
            << std::chrono::duration<double>(Clock::now() - start).count() << " s)\n";
  return log.problems;
}

// DIR/<parent>-<stem>.png: index.html pages in different folders keep apart.
std::string screenshotPath(const Options& options, const fs::path& file) {
  if (options.files.size() == 1 && !options.screenshot.empty()) return options.screenshot;
  if (options.screenshotDir.empty()) return {};
  return (fs::path(options.screenshotDir) /
          (file.parent_path().filename().string() + "-" + file.stem().string() + ".png"))
      .string();
}

int check(const Options& options) {
  std::vector<fs::path> files;
  for (const auto& f : options.files) {
    std::error_code ec;
    const fs::path file = fs::absolute(f, ec);
    if (ec || !fs::is_regular_file(file)) {
      std::cerr << f << ": error: not a file\n";
      return kExitUsage;
    }
    files.push_back(file);
  }
  if (!options.screenshotDir.empty()) {
    std::error_code ec;
    fs::create_directories(options.screenshotDir, ec);
  }
  if (::access(options.chromium.c_str(), X_OK) != 0) {
    std::cout << "SKIP: no Chromium at " << options.chromium << " (./setup.sh --tests)\n";
    return kExitSkip;
  }
  char profileTemplate[] = "/tmp/html_check.XXXXXX";
  if (!::mkdtemp(profileTemplate)) {
    std::cerr << "error: mkdtemp: " << std::strerror(errno) << "\n";
    return kExitEnvironment;
  }
  const fs::path profile = profileTemplate;
  std::size_t problems = 0;
  int result = kExitClean;
  {
    Browser browser(options, profile);
    try {
      for (const fs::path& file : files) {
        problems += checkPage(browser, file, screenshotPath(options, file), options).size();
      }
      try {
        browser.call("Browser.close");
      } catch (const BrowserFailure&) {
        // It closed its pipe while answering: that is what closing does.
      }
    } catch (const BrowserFailure& f) {
      std::cerr << "error: " << f.what << "\nChromium's log (last lines):\n" << browser.logTail();
      result = kExitEnvironment;
    }
  }
  std::error_code ec;
  fs::remove_all(profile, ec);
  if (result != kExitClean) return result;
  return problems ? kExitProblem : kExitClean;
}

constexpr const char* kUsage =
    "usage: html_check [--chromium PATH] [--screenshot OUT.png | --screenshot-dir DIR]\n"
    "                  [--timeout SECONDS] [--width PX] FILE.html...\n";

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << arg << " needs a value\n" << kUsage;
        std::exit(kExitUsage);
      }
      return argv[++i];
    };
    if (arg == "--chromium")
      options.chromium = value();
    else if (arg == "--screenshot")
      options.screenshot = value();
    else if (arg == "--screenshot-dir")
      options.screenshotDir = value();
    else if (arg == "--timeout")
      options.timeoutSeconds = std::atoi(value().c_str());
    else if (arg == "--width")
      options.width = std::atoi(value().c_str());
    else if (!arg.starts_with("-"))
      options.files.push_back(arg);
    else {
      std::cerr << kUsage;
      return kExitUsage;
    }
  }
  if (options.files.empty() || options.timeoutSeconds <= 0 || options.width <= 0 ||
      (!options.screenshot.empty() && options.files.size() > 1)) {
    std::cerr << kUsage;
    return kExitUsage;
  }
  return check(options);
}
