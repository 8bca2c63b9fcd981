// hlslc batch <jobs.txt> [-j N] [--keep-going]: many compiles (shader permutations) in one process, on all
// cores. Each job is an ordinary compile command line run by CompileJob (compile_job.cpp), the code hlslc
// itself runs; each job's diagnostics are printed together and in job order, whatever order the jobs finish in.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include "compiler/support/diag.h"
#include "compiler/support/files.h"
#include "compiler/support/progress.h"
#include "compiler/tool/commands.h"
#include "compiler/tool/compile_job.h"

namespace hlslc::tool {

namespace {

const char* kUsage = R"(usage: hlslc batch <jobs.txt> [-j N] [--keep-going]

Runs many compiles in one process. Each line of the job file is one compile command line (the options and the
input, as after `hlslc`; a leading `hlslc` is allowed); empty lines and lines starting with # are skipped.
Words are separated by spaces; "..." or '...' quote a word (inside "...", \" and \\ are escapes).
Relative paths in a job (input, outputs, /I, @files) are relative to the job file's directory.
  -j N          run N jobs at once (default: the number of hardware threads)
  --keep-going, -k
                run every job even after one failed (default: start no new job after a failure)
Each job's diagnostics are printed together, in job order, after a line naming the job (jobs.txt:LINE: ...).
Exit status: 0 when every job succeeded, 1 when any failed or was not run, 2 for a bad job file or option.
A progress line ([n/N] job) is drawn on stderr when it is a terminal.
)";

struct Job {
  int line = 0;
  std::string text;  // the line as written (trimmed), for the job header and the progress line
  std::vector<std::string> args;
};

// Splits a job line into words; false (with `error`) for an unterminated quote.
bool SplitWords(const std::string& line, std::vector<std::string>& words, std::string& error) {
  std::string cur;
  bool have = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (c == ' ' || c == '\t') {
      if (have) words.push_back(cur);
      cur.clear();
      have = false;
      continue;
    }
    if (c == '"' || c == '\'') {
      char q = c;
      size_t start = i;
      have = true;
      for (++i; i < line.size() && line[i] != q; ++i) {
        if (q == '"' && line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == '"' || line[i + 1] == '\\')) ++i;
        cur += line[i];
      }
      if (i >= line.size()) {
        error = fmt::format("unterminated quote (the {} at column {})", q == '"' ? "\"" : "'", start + 1);
        return false;
      }
      continue;
    }
    cur += c;
    have = true;
  }
  if (have) words.push_back(cur);
  return true;
}

// Reads the job file; on errors returns nullopt after adding `file:line: error: ...` lines to `errors`.
std::optional<std::vector<Job>> ReadJobs(const std::string& path, std::string& errors) {
  auto text = ReadFile(path);
  if (!text) {
    errors += fmt::format("hlslc batch: error: cannot read the job file '{}'\n", path);
    return std::nullopt;
  }
  std::vector<Job> jobs;
  size_t pos = 0;
  int lineNo = 0;
  bool ok = true;
  while (pos < text->size()) {
    size_t end = text->find('\n', pos);
    if (end == std::string::npos) end = text->size();
    std::string line = text->substr(pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    size_t last = line.find_last_not_of(" \t");
    Job job;
    job.line = lineNo;
    job.text = Printable(line.substr(first, last - first + 1));
    std::string error;
    if (!SplitWords(line, job.args, error)) {
      errors += fmt::format("{}:{}: error: {}\n", path, lineNo, error);
      ok = false;
      continue;
    }
    if (!job.args.empty() && job.args[0] == "hlslc") job.args.erase(job.args.begin());
    static const char* kSubcommands[] = {"batch", "fit", "render", "asm", "disasm"};
    bool sub = false;
    for (const char* s : kSubcommands) sub = sub || (!job.args.empty() && job.args[0] == s);
    if (sub || job.args.empty()) {
      errors += fmt::format("{}:{}: error: a job is a compile command line (options and an input file){}\n", path,
                            lineNo, sub ? fmt::format(", not the subcommand '{}'", job.args[0]) : "");
      ok = false;
      continue;
    }
    jobs.push_back(std::move(job));
  }
  if (!ok) return std::nullopt;
  return jobs;
}

}  // namespace

int Batch(const std::vector<std::string>& args) {
  std::string jobFile;
  unsigned threads = 0;
  bool keepGoing = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--keep-going" || a == "-k") {
      keepGoing = true;
    } else if (a.rfind("-j", 0) == 0) {
      std::string v = a.size() > 2 ? a.substr(2) : (i + 1 < args.size() ? args[++i] : "");
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 1024) {
        std::fprintf(stderr, "hlslc batch: error: -j needs a number of jobs from 1 to 1024, not '%s'\n", v.c_str());
        return 2;
      }
      threads = unsigned(n);
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "hlslc batch: error: unknown option '%s' (see hlslc batch --help)\n", a.c_str());
      return 2;
    } else if (!jobFile.empty()) {
      std::fprintf(stderr, "hlslc batch: error: more than one job file ('%s' and '%s')\n", jobFile.c_str(), a.c_str());
      return 2;
    } else {
      jobFile = a;
    }
  }
  if (jobFile.empty()) {
    std::fputs("hlslc batch: error: no job file\n\n", stderr);
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string errors;
  auto jobs = ReadJobs(jobFile, errors);
  if (!jobs) {
    std::fputs(errors.c_str(), stderr);
    return 2;
  }
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, std::max<size_t>(1, jobs->size())));

  JobEnv env;
  env.stderrIsTerminal = isatty(2);
  env.noColor = std::getenv("NO_COLOR") != nullptr;
  size_t slash = jobFile.find_last_of('/');
  if (slash != std::string::npos) env.baseDir = jobFile.substr(0, slash + 1);

  // Workers take the next job index; the main thread prints finished jobs in order.
  const size_t n = jobs->size();
  std::vector<std::optional<JobOutput>> results(n);
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  size_t finished = 0;
  size_t lastFinished = 0;
  auto worker = [&]() {
    for (;;) {
      if (stop.load()) return;
      size_t i = next.fetch_add(1);
      if (i >= n) return;
      JobOutput out = CompileJob((*jobs)[i].args, env);
      bool failed = out.status != 0;
      {
        std::lock_guard<std::mutex> lock(mu);
        results[i] = std::move(out);
        ++finished;
        lastFinished = i;
      }
      if (failed && !keepGoing) stop.store(true);
      cv.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);

  Progress progress(stderr);
  size_t printed = 0, ok = 0, failed = 0;
  auto print = [&](JobOutput& r) {
    const Job& job = (*jobs)[printed++];
    if (!r.err.empty() || !r.out.empty()) progress.Clear();
    if (!r.err.empty()) {
      std::fprintf(stderr, "%s:%d: %s\n", jobFile.c_str(), job.line, job.text.c_str());
      std::fputs(r.err.c_str(), stderr);
    }
    std::fputs(r.out.c_str(), stdout);
    std::fflush(stdout);
    ++(r.status == 0 ? ok : failed);
  };
  for (;;) {
    std::vector<JobOutput> ready;
    size_t done = 0, last = 0;
    bool idle = false;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(200),
                  [&] { return (printed < n && results[printed]) || finished == n; });
      for (size_t i = printed; i < n && results[i]; ++i) {
        ready.push_back(std::move(*results[i]));
        results[i].reset();
      }
      done = finished;
      last = lastFinished;
      // Stopped after a failure: every job that was started has finished.
      idle = stop.load() && finished == std::min(n, next.load());
    }
    for (JobOutput& r : ready) print(r);
    // drawn before the loop can end, so a batch whose jobs all finished before the first wake-up shows its
    // line too (the final [n/n] is always drawn, then cleared with the summary)
    if (done > 0) progress.Update(done, n, (*jobs)[last].text);
    if (printed == n || idle) break;
  }
  for (std::thread& t : pool) t.join();
  // A job that a worker started just as the batch stopped is printed too (jobs start in order: no gaps).
  while (printed < n && results[printed]) print(*results[printed]);
  progress.Clear();
  int status = failed ? 1 : 0;
  size_t notRun = n - ok - failed;
  if (notRun) status = 1;
  std::string summary = fmt::format("hlslc batch: {} job{}: {} succeeded, {} failed", n, n == 1 ? "" : "s", ok, failed);
  if (notRun) summary += fmt::format(", {} not run (a job failed; --keep-going runs them all)", notRun);
  std::fprintf(stderr, "%s\n", summary.c_str());
  return status;
}

}  // namespace hlslc::tool
