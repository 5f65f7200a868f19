// hppm soak: plans many generated scenarios and checks that every run ends cleanly (docs/reliability.md).
// A run is a problem when it crashes, hangs (overruns its CPU deadline), yields a NaN, reports reached_goal
// on a path the independent re-verification rejects, or ends without a named status and reason. Each case
// runs in a forked child, so a crash or hang is recorded with its seed and the soak goes on; `hppm soak
// --count 1
// --seed N` reproduces any case (the generator is deterministic per seed).

#include <poll.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "Cli.h"
#include "Progress.h"
#include "RunOptions.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/tools/ScenarioGen.h"

namespace hppm::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Deadlines are in CPU time of the planning thread: on a shared machine (CI, several builds at once) wall
// time says little about how much work a run did, and a hang is work that does not end.
double cpuSeconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double threadCpuSeconds() {
    return cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
}

std::atomic<std::uint64_t> g_currentSeed{0};
std::atomic<bool> g_running{false};

// Async-signal-safe: only write(2) and a hand-rolled number.
void writeSeedAndDie(int sig) {
    if (g_running.load()) {
        char buf[96] = "\nhppm soak: CRASH (signal ";
        size_t n = 0;
        while (buf[n]) ++n;
        auto put = [&](std::uint64_t x) {
            char tmp[24];
            int k = 0;
            do {
                tmp[k++] = static_cast<char>('0' + x % 10);
                x /= 10;
            } while (x && k < 24);
            while (k) buf[n++] = tmp[--k];
        };
        put(static_cast<std::uint64_t>(sig));
        for (const char* s = ") on seed "; *s; ++s) buf[n++] = *s;
        put(g_currentSeed.load());
        buf[n++] = '\n';
        [[maybe_unused]] const auto w = ::write(2, buf, n);
    }
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

// Aborts the process (with the seed) when one plan burns far more CPU than its deadline allows: the stop
// predicate is not honoured (a hang), and that must not stall CI silently. Polls the planning thread's CPU
// clock.
class Watchdog {
public:
    explicit Watchdog(double limitSeconds) : m_limit(limitSeconds) {
        pthread_getcpuclockid(pthread_self(), &m_clock);
        m_thread = std::thread([this] { loop(); });
    }
    ~Watchdog() {
        {
            std::lock_guard lk(m_mutex);
            m_quit = true;
        }
        m_cv.notify_all();
        m_thread.join();
    }
    void arm() {
        std::lock_guard lk(m_mutex);
        m_armedAt = cpuSeconds(m_clock);
        m_armed = true;
    }
    void disarm() {
        std::lock_guard lk(m_mutex);
        m_armed = false;
    }

private:
    void loop() {
        std::unique_lock lk(m_mutex);
        while (!m_quit) {
            m_cv.wait_for(lk, std::chrono::milliseconds(250));
            if (m_armed && !m_quit && cpuSeconds(m_clock) - m_armedAt > m_limit) {
                std::fprintf(stderr, "\nhppm soak: HANG: seed %llu used more than %.1f s of CPU; aborting\n",
                             static_cast<unsigned long long>(g_currentSeed.load()), m_limit);
                std::fflush(stderr);
                std::abort();
            }
        }
    }
    double m_limit;
    clockid_t m_clock{};
    std::mutex m_mutex;
    std::condition_variable m_cv;
    double m_armedAt = 0;
    bool m_armed = false;
    bool m_quit = false;
    std::thread m_thread;
};

struct CaseRecord {
    std::uint64_t seed = 0;
    std::string status;  // statusName(), or "crash" / "hang" for a child that died or was killed
    double ms = 0;
    int links = 0;
    int obstacles = 0;
    int steps = 0;
    std::string features;
    std::string problem;  // empty = clean
};

bool finiteOrInf(double d) {
    return !std::isnan(d);
}

// The checks every run must pass; returns the problem or "".
std::string checkRun(const Scenario& s, const PlanResult& r, const PlanOverrides& ov, double ms,
                     double limitMs) {
    if (r.status == Status::InvalidInput) return "the generator produced an invalid scenario: " + r.reason;
    if (r.reason.empty()) return std::string("status ") + statusName(r.status) + " without a reason";
    for (size_t i = 0; i < r.path.size(); ++i) {
        if (!r.path[i].allFinite()) return "non-finite value in path row " + std::to_string(i);
        if (r.path[i].size() != s.dof()) return "path row " + std::to_string(i) + " has the wrong size";
    }
    for (size_t i = 0; i < r.lambda.size(); ++i) {
        if (!std::isfinite(r.lambda[i])) return "non-finite lambda in row " + std::to_string(i);
    }
    if (r.lambda.size() != r.path.size()) return "lambda and path row counts differ";
    if (!finiteOrInf(r.verify.minClearance.clearance) || !finiteOrInf(r.verify.maxJointStep) ||
        !std::isfinite(r.seconds)) {
        return "NaN in the verification result";
    }
    // Hang: the planner must honour the stop predicate promptly (it checks every few steps).
    if (ms > 2.0 * limitMs + 1000.0) return "overran its deadline: " + std::to_string(ms) + " ms";
    if (r.status == Status::Cancelled) return {};
    if (r.status != Status::ReachedGoal) {
        if (r.status == Status::Unsafe && r.verify.ok)
            return "unsafe although the verifier accepted the path";
        return {};
    }
    // Success: re-verify independently of the planner's own verdict.
    if (r.path.empty()) return "reached_goal with an empty path";
    const PlannerSettings t = applied(s.planner, ov);
    VerifyOptions vo;
    vo.maxJointStep = std::max(0.1, 2.0 * (t.adaptiveRadius ? t.maxRadius() : t.sphereRadius));
    const VerifyResult v = Validity::forScenario(s).verify(r.path, &s.start, &s.goal, vo);
    if (!v.ok) return "UNVERIFIED SUCCESS: reached_goal but re-verification rejects the path: " + v.reason;
    // Every via pose is visited, in order.
    size_t row = 0;
    for (size_t k = 0; k < s.via.size(); ++k) {
        while (row < r.path.size() && (r.path[row] - s.via[k]).lpNorm<Eigen::Infinity>() > 1e-6) ++row;
        if (row == r.path.size())
            return "UNVERIFIED SUCCESS: the path never visits via[" + std::to_string(k) + "]";
    }
    return {};
}

// One case in a forked child, so that a crash or a hang is recorded with its seed and the soak goes on. The
// child plans, checks and writes "status\tcpu_ms\tsteps\tproblem\n" to a pipe; the parent kills it when
// its CPU time passes `hangS`.
struct ChildOutcome {
    bool finished = false;
    std::string line;
    std::string problem;  // crash / hang, when not finished
};

template <typename RunFn>
ChildOutcome runIsolated(RunFn run, double hangS) {
    ChildOutcome out;
    int fds[2];
    if (pipe(fds) != 0) {
        out.problem = "cannot create a pipe";
        return out;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0) {
        out.problem = "cannot fork";
        return out;
    }
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive an interrupted soak
        close(fds[0]);
        const std::string line = run();
        size_t off = 0;
        while (off < line.size()) {
            const ssize_t w = ::write(fds[1], line.data() + off, line.size() - off);
            if (w <= 0) break;
            off += static_cast<size_t>(w);
        }
        close(fds[1]);
        std::fflush(stdout);
        std::fflush(stderr);
        _exit(0);
    }
    close(fds[1]);
    clockid_t cpu{};
    const bool haveClock = clock_getcpuclockid(pid, &cpu) == 0;
    bool killed = false;
    char buf[4096];
    for (;;) {
        pollfd pf{fds[0], POLLIN, 0};
        const int pr = poll(&pf, 1, 100);
        if (pr > 0) {
            const ssize_t n = ::read(fds[0], buf, sizeof buf);
            if (n <= 0) break;  // EOF: the child is done (or died)
            out.line.append(buf, static_cast<size_t>(n));
            continue;
        }
        if (!killed && haveClock && cpuSeconds(cpu) > hangS) {
            kill(pid, SIGKILL);
            killed = true;
        }
    }
    close(fds[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    if (killed) {
        out.problem = "HANG: used more than " + std::to_string(hangS) + " s of CPU; killed";
    } else if (WIFSIGNALED(st)) {
        out.problem = "CRASH: signal " + std::to_string(WTERMSIG(st));
    } else if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || out.line.empty() || out.line.back() != '\n') {
        out.problem =
            "CRASH: the child exited with status " + std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    } else {
        out.finished = true;
    }
    return out;
}

struct SoakArgs {
    long long n = 100;
    unsigned long long seed0 = 1;
    SettingOverrides run;  // the planner options (RunOptions): --max-steps defaults to 3000 here
    double limitMs = 2000;
    int nSlow = 10;
    double hangS = 40;
    QString dir, json;  // empty = not asked for
    bool dumpAll = false, isolate = true, verbose = false;
};

// Parses and checks the options; an exit code when the command must stop here.
std::optional<int> parseSoakArgs(const QStringList& args, SoakArgs& a) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral("hppm soak: plan N generated scenarios (seeds S .. S+N-1) with a step and time "
                              "limit and check that\n"
                              "every run ends with a verified path or a named failure status: no crash, "
                              "hang, NaN or unverified\n"
                              "success. Prints the status histogram and the slowest cases. Exit 0 = no "
                              "problem, 1 = problems."));
    QCommandLineOption count(QStringLiteral("count"), QStringLiteral("number of scenarios (default 100)"),
                             QStringLiteral("N"), QStringLiteral("100"));
    QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("first seed (default 1)"),
                            QStringLiteral("S"), QStringLiteral("1"));
    QCommandLineOption timeLimit(QStringLiteral("time-limit-ms"),
                                 QStringLiteral("CPU-time deadline per scenario, ms (default 2000)"),
                                 QStringLiteral("T"), QStringLiteral("2000"));
    QCommandLineOption json(QStringLiteral("json"), QStringLiteral("write the summary as JSON to FILE"),
                            QStringLiteral("FILE"));
    QCommandLineOption dumpDir(QStringLiteral("dump-dir"),
                               QStringLiteral("write each problem case (scenario + report) to DIR"),
                               QStringLiteral("DIR"));
    QCommandLineOption dumpAll(QStringLiteral("dump-all"),
                               QStringLiteral("with --dump-dir: write every case"));
    QCommandLineOption slowest(QStringLiteral("slowest"),
                               QStringLiteral("slowest cases to list (default 10)"), QStringLiteral("K"),
                               QStringLiteral("10"));
    QCommandLineOption hang(
        QStringLiteral("hang-s"),
        QStringLiteral("CPU seconds after which one run counts as hung and the soak aborts "
                       "with its seed (default max(30, 20 x the time limit))"),
        QStringLiteral("S"));
    QCommandLineOption inProcess(QStringLiteral("in-process"),
                                 QStringLiteral("plan in this process (for a debugger) instead of one forked "
                                                "child per case; a crash then ends the soak"));
    QCommandLineOption verbose(QStringLiteral("verbose"), QStringLiteral("one line per case"));
    p.addOptions({count, seed, timeLimit, json, dumpDir, dumpAll, slowest, hang, inProcess, verbose});
    // The planner settings for every scene (the generator draws them per scene otherwise); the step limit
    // defaults to 3000 so that a failing scene ends soon.
    SettingOverrides fallback;
    fallback.maxSteps = 3000;
    const RunOptions runOptions(p, fallback);
    p.process(args);
    if (!p.positionalArguments().isEmpty())
        return usageError(p, QStringLiteral("soak takes no positional arguments"));

    Options o(p);
    a.n = o.number(count, atLeast(1LL));
    a.seed0 = o.number(seed, atLeast(0ULL));
    a.limitMs = o.number(timeLimit, positive());
    a.nSlow = o.number(slowest, atLeast(0));
    a.hangS = o.number(hang, positive(), std::max(30.0, 20.0 * a.limitMs / 1000.0));
    runOptions.read(o, a.run);
    if (!o.ok()) return o.fail();
    a.dir = p.value(dumpDir);
    if (!a.dir.isEmpty() && !QDir().mkpath(a.dir))
        return inputError(a.dir.toStdString() + ": cannot create the directory");
    a.json = p.value(json);
    a.dumpAll = p.isSet(dumpAll);
    a.isolate = !p.isSet(inProcess);
    a.verbose = p.isSet(verbose);
    return std::nullopt;
}

// Plans, checks, dumps the report (when asked) and returns "status\tcpu_ms\tsteps\tproblem\n".
std::string planAndCheck(const SoakArgs& a, std::uint64_t sd, const Scenario& s, Watchdog* watchdog) {
    PlanOverrides ov;
    static_cast<SettingOverrides&>(ov) = a.run;
    const double start = threadCpuSeconds(), deadline = start + a.limitMs / 1000.0;
    if (watchdog) watchdog->arm();
    const PlanResult r = plan(s, ov, [deadline] { return threadCpuSeconds() >= deadline; });
    if (watchdog) watchdog->disarm();
    const double ms = (threadCpuSeconds() - start) * 1000.0;
    std::string problem = checkRun(s, r, ov, ms, a.limitMs);
    if (!a.dir.isEmpty() && (a.dumpAll || !problem.empty())) {
        const QString base = QDir(a.dir).filePath(QStringLiteral("gen-%1").arg(sd));
        QJsonObject rep = io::planReport(s, r);
        rep["soak_problem"] = QString::fromStdString(problem);
        const auto e = io::saveJson(QJsonDocument(rep).toJson(QJsonDocument::Indented),
                                    base + QStringLiteral("-report.json"));
        if (!e.empty()) std::fprintf(stderr, "hppm soak: %s\n", e.c_str());
    }
    for (char& ch : problem) {
        if (ch == '\n' || ch == '\t') ch = ' ';
    }
    return std::string(statusName(r.status)) + "\t" + std::to_string(ms) + "\t" +
           std::to_string(r.totals.steps) + "\t" + problem + "\n";
}

// One case: generated, planned (in a forked child unless in-process), checked; dumped when asked.
CaseRecord runCase(const SoakArgs& a, std::uint64_t sd, Watchdog* watchdog) {
    g_currentSeed = sd;
    const GeneratedScenario g = generateScenario(sd);
    const Scenario& s = g.scenario;
    CaseRecord c;
    c.seed = sd;
    c.links = s.dof();
    c.obstacles = static_cast<int>(s.obstacles.size());
    c.features = g.features;
    std::string line;
    if (a.isolate) {
        const ChildOutcome oc = runIsolated([&] { return planAndCheck(a, sd, s, watchdog); }, a.hangS);
        if (oc.finished) {
            line = oc.line;
        } else {
            c.status = oc.problem.rfind("HANG", 0) == 0 ? "hang" : "crash";
            c.problem = oc.problem;
            c.ms = c.status == "hang" ? a.hangS * 1000.0 : 0.0;
        }
    } else {
        line = planAndCheck(a, sd, s, watchdog);
    }
    if (!line.empty()) {
        const QList<QByteArray> f = QByteArray::fromStdString(line).trimmed().split('\t');
        c.status = f.value(0).toStdString();
        c.ms = f.value(1).toDouble();
        c.steps = f.value(2).toInt();
        c.problem = f.size() > 3 ? f.mid(3).join(' ').toStdString() : std::string();
    }
    if (!a.dir.isEmpty() && (a.dumpAll || !c.problem.empty())) {
        const QString base = QDir(a.dir).filePath(QStringLiteral("gen-%1").arg(sd));
        const auto e = io::saveScenario(s, base + QStringLiteral(".json"));
        if (!e.empty()) std::fprintf(stderr, "hppm soak: %s\n", e.c_str());
    }
    return c;
}

struct SoakTally {
    std::map<std::string, long long> histogram;
    std::vector<CaseRecord> cases;
    long long problems = 0, crashes = 0, hangs = 0, nans = 0, unverified = 0;
    double seconds = 0;

    void add(CaseRecord c) {
        ++histogram[c.status];
        if (!c.problem.empty()) {
            ++problems;
            if (c.status == "crash") ++crashes;
            if (c.status == "hang" || c.problem.find("overran") != std::string::npos) ++hangs;
            if (c.problem.find("non-finite") != std::string::npos ||
                c.problem.find("NaN") != std::string::npos)
                ++nans;
            if (c.problem.find("UNVERIFIED") != std::string::npos) ++unverified;
        }
        cases.push_back(std::move(c));
    }
    // The `k` slowest cases, slowest first.
    std::vector<const CaseRecord*> slowest(int k) const {
        std::vector<const CaseRecord*> order;
        for (const auto& c : cases) order.push_back(&c);
        std::sort(order.begin(), order.end(),
                  [](const CaseRecord* x, const CaseRecord* y) { return x->ms > y->ms; });
        order.resize(std::min(order.size(), static_cast<size_t>(k)));
        return order;
    }
};

// Every case in turn, with the progress line on a terminal (a plain line every 1000 cases otherwise).
SoakTally runSoak(const SoakArgs& a) {
    for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGILL, SIGBUS}) std::signal(sig, writeSeedAndDie);
    g_running = true;
    // In-process runs (for a debugger) get a watchdog thread instead of the parent's CPU-time limit.
    std::unique_ptr<Watchdog> watchdog;
    if (!a.isolate) watchdog = std::make_unique<Watchdog>(a.hangS);
    SoakTally t;
    t.cases.reserve(static_cast<size_t>(a.n));
    Progress progress("soak", a.n);
    progress.setLogEvery(1000);
    const auto t0 = Clock::now();
    for (long long i = 0; i < a.n; ++i) {
        const std::uint64_t sd = a.seed0 + static_cast<std::uint64_t>(i);
        progress.update(i, "seed " + std::to_string(sd) + ", " + std::to_string(t.problems) + " problem(s)");
        CaseRecord c = runCase(a, sd, watchdog.get());
        if (!c.problem.empty() || a.verbose) progress.clear();
        if (!c.problem.empty()) {
            std::fprintf(stderr, "PROBLEM seed %llu (%s): %s\n", static_cast<unsigned long long>(sd),
                         c.features.c_str(), c.problem.c_str());
        }
        if (a.verbose) {
            std::printf("seed %llu  %-20s %8.1f ms cpu  %5d steps  %s\n", static_cast<unsigned long long>(sd),
                        c.status.c_str(), c.ms, c.steps, c.features.c_str());
            std::fflush(stdout);
        }
        t.add(std::move(c));
    }
    progress.finish();
    g_running = false;
    t.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return t;
}

void printSoakSummary(const SoakArgs& a, const SoakTally& t) {
    std::printf("soak: %lld scenarios (seeds %llu..%llu), max-steps %d, time limit %.0f ms, %.1f s total\n",
                a.n, a.seed0, a.seed0 + static_cast<unsigned long long>(a.n) - 1, *a.run.maxSteps, a.limitMs,
                t.seconds);
    std::printf("status histogram:\n");
    for (const auto& [name, k] : t.histogram) std::printf("  %-20s %6lld\n", name.c_str(), k);
    std::printf(
        "problems: %lld (crashes %lld, hangs %lld, NaN %lld, unverified successes %lld, other %lld)\n",
        t.problems, t.crashes, t.hangs, t.nans, t.unverified,
        t.problems - t.crashes - t.hangs - t.nans - t.unverified);
    const auto order = t.slowest(a.nSlow);
    if (!order.empty()) std::printf("slowest:\n");
    for (const auto* c : order) {
        std::printf("  seed %-8llu %9.1f ms cpu  %-20s %6d steps  %s\n",
                    static_cast<unsigned long long>(c->seed), c->ms, c->status.c_str(), c->steps,
                    c->features.c_str());
    }
}

QJsonObject caseJson(const CaseRecord& c) {
    QJsonObject x;
    x["seed"] = static_cast<double>(c.seed);
    x["status"] = QString::fromStdString(c.status);
    x["ms"] = c.ms;
    x["steps"] = c.steps;
    x["features"] = QString::fromStdString(c.features);
    if (!c.problem.empty()) x["problem"] = QString::fromStdString(c.problem);
    return x;
}

// The summary as JSON; "" or the error.
std::string writeSoakJson(const SoakArgs& a, const SoakTally& t) {
    QJsonObject o;
    o["format"] = "hppm-soak";
    o["count"] = static_cast<double>(a.n);
    o["first_seed"] = static_cast<double>(a.seed0);
    o["max_steps"] = *a.run.maxSteps;
    o["time_limit_ms"] = a.limitMs;
    o["seconds"] = t.seconds;
    QJsonObject h;
    for (const auto& [name, k] : t.histogram) h[QString::fromStdString(name)] = static_cast<double>(k);
    o["histogram"] = h;
    o["problems"] = static_cast<double>(t.problems);
    o["crashes"] = static_cast<double>(t.crashes);
    o["hangs"] = static_cast<double>(t.hangs);
    o["nans"] = static_cast<double>(t.nans);
    o["unverified_successes"] = static_cast<double>(t.unverified);
    QJsonArray slow, bad;
    for (const auto* c : t.slowest(a.nSlow)) slow.append(caseJson(*c));
    for (const auto& c : t.cases) {
        if (!c.problem.empty()) bad.append(caseJson(c));
    }
    o["slowest"] = slow;
    o["problem_cases"] = bad;
    return io::saveJson(QJsonDocument(o).toJson(QJsonDocument::Indented), a.json);
}

}  // namespace

int cmdSoak(const QStringList& args) {
    SoakArgs a;
    if (const auto exit = parseSoakArgs(args, a)) return *exit;
    const SoakTally t = runSoak(a);
    printSoakSummary(a, t);
    if (!a.json.isEmpty()) {
        if (const std::string err = writeSoakJson(a, t); !err.empty()) return inputError(err);
    }
    return t.problems == 0 ? kOk : kFailed;
}

}  // namespace hppm::cli
