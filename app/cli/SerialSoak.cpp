// hppm serial-soak: many path transfers to the in-process simulated CataLyst-5 with injected faults
// (docs/robot.md, "Serial soak"). Each send builds a path (random joint waypoints within the default
// profile's limits, or a built-in scenario's plan), arms faults one per attempt (hang-up at a random
// command, an error reply or power-off at a random move, a stalled move that outlasts the host's timeout),
// adds line noise and output latency, and resumes after every stop from the reported last acknowledged
// waypoint until the path is complete. It checks, against the simulator's own log of executed commands,
// that every reported last acknowledgement is right and that the arm executed every waypoint exactly once,
// in order. Deterministic per seed: send i uses seed S+i, so `--count 1 --seed S+i` reproduces it.

#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "Cli.h"
#include "Progress.h"
#include "SendPlan.h"
#include "hppm/io/Save.h"
#include "hppm/robot/JointPath.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SimTransport.h"

namespace hppm::cli {

namespace {

using namespace hppm::robot;
using soak::Fault;
using soak::faultName;
using soak::kFaults;
using soak::makePlan;
using soak::SendPlan;

struct Settings {
    double timeScale = 1e-4;    // simulator motion time factor
    double marginS = 0.5;       // host timeout margin, seconds (the profile's is 2 s)
    double sendTimeoutS = 120;  // wall-clock limit of one send, all attempts together
    bool verbose = false;
    QString recordDir;  // write each send's robot -> host bytes here
};

struct Totals {
    long long sends = 0, completed = 0, failedSends = 0, hangs = 0;
    long long waypoints = 0, maSent = 0, executed = 0;
    long long stops = 0, resumes = 0, reconnects = 0, unplannedStops = 0, unfired = 0, skippedReached = 0;
    long long lost = 0, duplicated = 0, outOfOrder = 0, wrongLastAck = 0;
    long long garbageSends = 0, delaySends = 0, builtinSends = 0, approachSends = 0;
    std::map<std::string, long long> injected;  // per fault kind
    std::map<std::string, long long> stopCause;
    QJsonArray failures;
};

// The `ma` lines the simulator executed, in order.
std::vector<std::string> executedMoves(const SimRobot& r) {
    std::vector<std::string> out;
    for (const std::string& l : r.executed()) {
        if (l.rfind("ma ", 0) == 0) out.push_back(l);
    }
    return out;
}

// One send: a RobotSession (the same one the studio's robot dock drives) over the in-process simulator,
// attempts until the path is complete, each with at most one armed fault, checked after every stop and at
// the end against the simulator's executed log.
class SendRun {
public:
    SendRun(std::uint64_t seed, const Settings& cfg, Totals& tot);
    // Runs to completion (or failure); adds to the totals; returns "" or why the send failed.
    std::string run();

private:
    struct Outcome {
        bool done = false, ok = false;
        QString message;
        int lastAcked = -1;
    };
    void connectSignals();
    void countSend();
    void armFault();
    bool attempt();
    void checkStop();
    void recover();
    void checkExecutedLog();
    void report();

    std::uint64_t m_seed;
    const Settings& m_cfg;
    Totals& m_tot;
    std::mt19937_64 m_rng;
    const RobotProfile m_simProfile = defaultProfile();
    SendPlan m_sp;
    int m_n = 0;
    std::vector<std::string> m_expected;
    double m_stallS = 0;
    RobotSession m_session;
    SimRobot* m_robot = nullptr;
    QByteArray m_transcript;
    long long m_maSent = 0;
    Outcome m_out;
    QEventLoop m_loop;
    QTimer m_deadline;
    QElapsedTimer m_clock;
    std::string m_problem;
    int m_from = 0;
    size_t m_nextFault = 0;
    std::string m_armed;   // the fault armed for the current attempt ("" = none)
    int m_unknownAt = -1;  // the waypoint whose execution the host cannot know after a timeout (-1 = none)
};

// The host expects the simulator's fast motion: timeouts scale with it, plus a short margin.
RobotProfile hostProfile(const Settings& cfg) {
    RobotProfile host = defaultProfile();
    host.timeoutFactor *= cfg.timeScale;
    host.timeoutMarginS = cfg.marginS;
    return host;
}

SendRun::SendRun(std::uint64_t seed, const Settings& cfg, Totals& tot)
    : m_seed(seed), m_cfg(cfg), m_tot(tot), m_rng(seed), m_session(hostProfile(cfg)) {
    m_sp = makePlan(m_simProfile, m_rng);
    const PreparedPath& path = m_sp.path;
    m_n = static_cast<int>(path.waypoints.size());
    for (const Joints& j : path.waypoints) m_expected.push_back(formatMa(j));
    // A stall outlasts the host's timeout for the longest move (the approach's included).
    const RobotProfile& host = m_session.profile();
    double longestS = *std::max_element(path.moveSeconds.begin(), path.moveSeconds.end());
    longestS = std::max(
        longestS, moveSeconds(m_simProfile, m_simProfile.readyDeg, path.waypoints.front(), path.speedPct));
    m_stallS = host.timeoutFactor * longestS + host.timeoutMarginS + 0.25;

    SimOptions so;
    so.timeScale = cfg.timeScale;
    so.seed = static_cast<unsigned>(seed);
    so.garbageRate = m_sp.garbage;
    auto transport = std::make_unique<SimTransport>(m_simProfile, so, m_sp.delayMs);
    m_robot = &transport->session().robot();
    if (!m_sp.approach) m_robot->place(path.waypoints.front());
    if (!cfg.recordDir.isEmpty()) {
        QObject::connect(transport.get(), &Transport::received, &m_session,
                         [this](const QByteArray& b) { m_transcript += b; });
    }
    m_session.open(std::move(transport));  // the simulator answers at once
    connectSignals();
    countSend();
}

void SendRun::connectSignals() {
    QObject::connect(&m_session, &RobotSession::traffic, &m_session,
                     [this](const QString& kind, const QString& text) {
                         if (kind == QLatin1String("tx") && text.startsWith(QLatin1String("ma "))) ++m_maSent;
                     });
    QObject::connect(&m_session, &RobotSession::transferFinished, &m_loop,
                     [this](bool k, const QString& m, int last) {
                         m_out = {true, k, m, last};
                         m_loop.quit();
                     });
    m_deadline.setSingleShot(true);
    QObject::connect(&m_deadline, &QTimer::timeout, &m_loop, &QEventLoop::quit);
}

void SendRun::countSend() {
    ++m_tot.sends;
    m_tot.waypoints += m_n;
    m_tot.builtinSends += m_sp.source != "random";
    m_tot.garbageSends += m_sp.garbage > 0;
    m_tot.delaySends += m_sp.delayMs > 0;
    m_tot.approachSends += m_sp.approach;
}

// Arms the next fault somewhere in what this attempt will send: 4 set-up commands, the moves, `w`.
void SendRun::armFault() {
    m_armed.clear();
    const int remaining = m_n - m_from;
    if (m_nextFault >= m_sp.faults.size() || remaining <= 0) return;
    SimOptions o = m_robot->options();
    Fault f = m_sp.faults[m_nextFault];
    const int move = 1 + static_cast<int>(m_rng() % static_cast<unsigned>(remaining));
    // A stalled move that does not move the arm cannot be told from one never executed (the pose is the
    // same either way), so stalls go to moves that move.
    const bool zeroFirst = m_from == 0 && !m_sp.approach;
    if (f == Fault::Slow && zeroFirst && move == 1 && remaining == 1) f = Fault::ErrorReply;
    switch (f) {
        case Fault::Hangup:
            o.dropAfter = m_robot->commandCount() + static_cast<int>(m_rng() % (5u + remaining));
            break;
        case Fault::ErrorReply:
            o.failCommand = m_robot->motionCount() + move;
            break;
        case Fault::PowerOff:
            o.powerOffAfter = m_robot->motionCount() + move - 1;
            break;
        case Fault::Slow:
            o.slowCommand = m_robot->motionCount() + (zeroFirst && move == 1 ? 2 : move);
            o.slowSeconds = m_stallS;
            break;
    }
    m_robot->setOptions(o);
    m_armed = faultName(f);
    ++m_tot.injected[m_armed];
    ++m_nextFault;
}

// One attempt from m_from; false when it ended the send (a hang, a refusal).
bool SendRun::attempt() {
    m_out.done = false;
    if (!m_session.start(m_sp.path, m_from, m_sp.approach && m_from == 0)) {
        m_problem = "the session refused to start: not connected";
        return false;
    }
    if (!m_out.done) {
        const double leftMs = m_cfg.sendTimeoutS * 1000.0 - static_cast<double>(m_clock.elapsed());
        m_deadline.start(static_cast<int>(std::max(1.0, leftMs)));
        m_loop.exec();
        m_deadline.stop();
    }
    if (m_out.done) return true;
    m_session.halt();
    ++m_tot.hangs;
    m_problem = "HANG: no outcome within the " + QString::number(m_cfg.sendTimeoutS).toStdString() +
                " s send timeout";
    return false;
}

// Stopped: which way, and is the reported last acknowledgement what the robot did?
void SendRun::checkStop() {
    const std::vector<std::string> ex = executedMoves(*m_robot);
    const QString& message = m_out.message;
    const int lastAcked = m_out.lastAcked;
    ++m_tot.stops;
    const bool timeout = message.contains(QLatin1String("timeout"));
    const std::string cause = timeout                                           ? "timeout"
                              : message.contains(QLatin1String("disconnected")) ? "disconnect"
                              : message.contains(QLatin1String("power"))        ? "power_off"
                                                                                : "error_reply";
    ++m_tot.stopCause[cause];
    if (m_armed.empty()) ++m_tot.unplannedStops;
    const bool prefix =
        ex.size() <= m_expected.size() && std::equal(ex.begin(), ex.end(), m_expected.begin());
    const size_t acked = static_cast<size_t>(lastAcked + 1);
    // Only a timeout leaves the robot's side unknown: the move may have run without its prompt arriving. It
    // stays unknown through later stops that come before any move is sent (a resume cut short in its
    // set-up), until a resume's `w` settles it.
    const bool unknown = timeout || m_unknownAt == lastAcked + 1;
    m_unknownAt = unknown ? lastAcked + 1 : -1;
    // The message names the last acknowledged waypoint, or says that none was (never "waypoint -1").
    const bool named = lastAcked >= 0
                           ? message.contains(QStringLiteral("last acknowledged waypoint %1").arg(lastAcked))
                           : (message.contains(QLatin1String("nothing was sent")) ||
                              message.contains(QLatin1String("no waypoint was acknowledged"))) &&
                                 !message.contains(QLatin1String("waypoint -1"));
    const bool right = prefix && lastAcked == m_session.lastAcked() && named &&
                       (ex.size() == acked || (unknown && ex.size() == acked + 1));
    if (!right) {
        ++m_tot.wrongLastAck;
        if (m_problem.empty())
            m_problem = "wrong last acknowledged waypoint " + std::to_string(lastAcked) + " after '" +
                        message.toStdString() + "': the robot executed " + std::to_string(ex.size()) +
                        " moves";
    }
}

// Clears the fault, restores power, reconnects when the line is down (or, after a timeout, when the plan says
// so), and resumes after the last acknowledged waypoint.
void SendRun::recover() {
    SimOptions o = m_robot->options();
    o.dropAfter = o.failCommand = o.powerOffAfter = o.slowCommand = -1;
    m_robot->setOptions(o);
    m_robot->setPower(true);
    const bool timeout = m_out.message.contains(QLatin1String("timeout"));
    const bool reconnect =
        !m_session.isConnected() || (timeout && m_nextFault > 0 && m_sp.reconnectAfter[m_nextFault - 1]);
    if (reconnect) {
        m_session.close();
        m_session.reopen();
        ++m_tot.reconnects;
    }
    ++m_tot.resumes;
    m_from = m_out.lastAcked + 1;
}

// The executed log against the path: every waypoint once, in order.
void SendRun::checkExecutedLog() {
    const std::vector<std::string> ex = executedMoves(*m_robot);
    m_tot.executed += static_cast<long long>(ex.size());
    std::map<std::string, int> count;
    for (const std::string& e : ex) ++count[e];
    long long lost = 0, dup = 0;
    for (const std::string& e : m_expected) {
        const int c = count[e];
        lost += c == 0;
        dup += std::max(0, c - 1);
    }
    const long long stray =
        static_cast<long long>(ex.size()) - (static_cast<long long>(m_expected.size()) - lost) - dup;
    const bool inOrder = ex == m_expected;
    if (m_problem.empty() && !m_out.ok) m_problem = "did not complete: " + m_out.message.toStdString();
    if (m_out.ok && !(lost == 0 && dup == 0 && inOrder && stray == 0)) {
        m_problem = "completed, but the executed log differs from the path: " + std::to_string(lost) +
                    " lost, " + std::to_string(dup) + " duplicated, " + std::to_string(stray) +
                    " not in the path" + (inOrder ? "" : ", out of order");
    }
    m_tot.lost += lost;
    m_tot.duplicated += dup;
    m_tot.outOfOrder += !inOrder && lost == 0 && dup == 0;
}

// Counts the outcome, records a failure, writes the transcript and the verbose line.
void SendRun::report() {
    if (m_out.ok && m_problem.empty()) {
        ++m_tot.completed;
    } else {
        ++m_tot.failedSends;
        if (m_problem.empty()) m_problem = "failed";
        QJsonObject f;
        f["seed"] = static_cast<qint64>(m_seed);
        f["problem"] = QString::fromStdString(m_problem);
        f["source"] = QString::fromStdString(m_sp.source);
        f["waypoints"] = m_n;
        m_tot.failures.append(f);
    }
    if (!m_cfg.recordDir.isEmpty()) {
        const QString out = QDir(m_cfg.recordDir).filePath(QStringLiteral("send-%1.bin").arg(m_seed));
        if (const std::string err = io::saveBytes(m_transcript, out); !err.empty())
            std::fprintf(stderr, "hppm: %s\n", err.c_str());
    }
    if (!m_cfg.verbose) return;
    std::string faults;
    for (const Fault f : m_sp.faults) faults += std::string(faults.empty() ? "" : ",") + faultName(f);
    std::printf("seed %llu: %s, %d waypoints at %d %%, faults [%s], garbage %.3f, delay %d ms%s: %s\n",
                static_cast<unsigned long long>(m_seed), m_sp.source.c_str(), m_n, m_sp.path.speedPct,
                faults.c_str(), m_sp.garbage, m_sp.delayMs, m_sp.approach ? ", approach" : "",
                m_problem.empty() ? "ok" : m_problem.c_str());
    std::fflush(stdout);
}

std::string SendRun::run() {
    m_clock.start();
    const size_t maxAttempts = m_sp.faults.size() + 6;
    for (size_t a = 0;; ++a) {
        if (a >= maxAttempts) {
            m_problem = "did not complete within " + std::to_string(maxAttempts) + " attempts";
            break;
        }
        armFault();
        if (!attempt()) break;
        if (m_out.ok) {
            if (!m_armed.empty()) ++m_tot.unfired;
            break;
        }
        checkStop();
        recover();
    }
    m_tot.maSent += m_maSent;
    for (const QString& l : m_session.transferLog()) {
        if (l.contains(QLatin1String("was reached before the stop"))) ++m_tot.skippedReached;
    }
    checkExecutedLog();
    report();
    return m_problem;
}

std::string runSend(std::uint64_t seed, const Settings& cfg, Totals& tot) {
    return SendRun(seed, cfg, tot).run();
}

// What the command line asks for.
struct SoakOptions {
    Settings cfg;
    long long count = 0;
    unsigned long long seed0 = 0;
    QString json;  // "" = no JSON summary
};

// Parses the command line into `opt`; returns -1 to go on, else the exit code (bad input, --help).
int parseOptions(const QStringList& args, SoakOptions& opt) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral(
                   "hppm serial-soak: N path transfers (seeds S .. S+N-1) to the in-process simulated robot "
                   "with injected\n"
                   "faults (hang-ups, error replies, power-off, stalled moves, line noise, latency). After "
                   "every stop it checks\n"
                   "the reported last acknowledged waypoint against the simulator's log and resumes; at the "
                   "end every\n"
                   "waypoint must have been executed exactly once, in order. Exit 0 = all matched, 1 = "
                   "problems."));
    const QCommandLineOption count(QStringLiteral("count"), QStringLiteral("number of sends (default 100)"),
                                   QStringLiteral("N"), QStringLiteral("100"));
    const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("first seed (default 1)"),
                                  QStringLiteral("S"), QStringLiteral("1"));
    const QCommandLineOption json(QStringLiteral("json"), QStringLiteral("write the summary as JSON to FILE"),
                                  QStringLiteral("FILE"));
    const QCommandLineOption timeScale(QStringLiteral("time-scale"),
                                       QStringLiteral("simulator motion time factor (default 0.0001)"),
                                       QStringLiteral("F"), QStringLiteral("0.0001"));
    const QCommandLineOption margin(QStringLiteral("timeout-margin-ms"),
                                    QStringLiteral("host timeout margin per command, ms (default 500)"),
                                    QStringLiteral("MS"), QStringLiteral("500"));
    const QCommandLineOption sendTimeout(
        QStringLiteral("send-timeout-s"),
        QStringLiteral("wall-clock limit of one send; past it the send counts as hung (default 120)"),
        QStringLiteral("S"), QStringLiteral("120"));
    const QCommandLineOption record(
        QStringLiteral("record"),
        QStringLiteral("write each send's robot-to-host bytes to DIR/send-<seed>.bin"),
        QStringLiteral("DIR"));
    const QCommandLineOption verbose(QStringLiteral("verbose"), QStringLiteral("one line per send"));
    p.addOptions({count, seed, json, timeScale, margin, sendTimeout, record, verbose});
    p.process(args);
    if (!p.positionalArguments().isEmpty())
        return usageError(p, QStringLiteral("serial-soak takes no positional arguments"));
    Options o(p);
    Settings& cfg = opt.cfg;
    opt.count = o.number(count, atLeast(1LL));
    opt.seed0 = o.number(seed, atLeast(0ULL));
    opt.json = p.value(json);
    cfg.timeScale = o.number(timeScale, closed(1e-6, 1.0));
    cfg.marginS = o.number(margin, closed(50.0, 60000.0)) / 1000.0;
    cfg.sendTimeoutS = o.number(sendTimeout, closed(1.0, 3600.0));
    cfg.verbose = o.flag(verbose);
    cfg.recordDir = p.value(record);
    if (!o.ok()) return o.fail();
    if (!cfg.recordDir.isEmpty() && !QDir().mkpath(cfg.recordDir))
        return inputError(cfg.recordDir.toStdString() + ": cannot create the directory");
    return -1;
}

// Whether the soak found nothing wrong.
bool clean(const Totals& tot) {
    return tot.completed == tot.sends && tot.lost == 0 && tot.duplicated == 0 && tot.outOfOrder == 0 &&
           tot.wrongLastAck == 0 && tot.hangs == 0;
}

void printSummary(const SoakOptions& opt, Totals& tot, double secs) {
    const unsigned long long seed0 = opt.seed0;
    const long long n = opt.count;
    std::printf("serial soak: %lld sends (seeds %llu..%llu) in %.1f s\n", tot.sends, seed0,
                seed0 + static_cast<unsigned long long>(n) - 1, secs);
    std::printf("  completed %lld, failed %lld, hung %lld\n", tot.completed, tot.failedSends, tot.hangs);
    std::printf("  paths: %lld built-in plans, %lld random; %lld with an approach move\n", tot.builtinSends,
                tot.sends - tot.builtinSends, tot.approachSends);
    std::printf("  faults injected:");
    for (const Fault f : kFaults) std::printf(" %s %lld", faultName(f), tot.injected[faultName(f)]);
    std::printf("; sends with garbage %lld, with output delay %lld; armed but not reached %lld\n",
                tot.garbageSends, tot.delaySends, tot.unfired);
    std::printf("  stops %lld (", tot.stops);
    bool first = true;
    for (const auto& [k, v] : tot.stopCause) {
        std::printf("%s%s %lld", first ? "" : ", ", k.c_str(), v);
        first = false;
    }
    std::printf("), unplanned %lld; resumes %lld, reconnects %lld\n", tot.unplannedStops, tot.resumes,
                tot.reconnects);
    std::printf("  waypoints %lld, ma sent %lld, executed %lld, reached before a stop and not resent %lld\n",
                tot.waypoints, tot.maSent, tot.executed, tot.skippedReached);
    std::printf("  lost %lld, duplicated %lld, out of order %lld, wrong last-ack %lld\n", tot.lost,
                tot.duplicated, tot.outOfOrder, tot.wrongLastAck);
    std::printf("%s\n", clean(tot) ? "OK: every transfer completed with the executed log matching its path"
                                   : "PROBLEMS (seeds above)");
}

QJsonObject summaryJson(const SoakOptions& opt, Totals& tot, double secs) {
    const unsigned long long seed0 = opt.seed0;
    const Settings& cfg = opt.cfg;
    QJsonObject o;
    o["sends"] = tot.sends;
    o["first_seed"] = static_cast<qint64>(seed0);
    o["seconds"] = secs;
    o["completed"] = tot.completed;
    o["failed"] = tot.failedSends;
    o["hangs"] = tot.hangs;
    o["builtin_paths"] = tot.builtinSends;
    o["approach_sends"] = tot.approachSends;
    QJsonObject inj;
    for (const Fault f : kFaults) inj[faultName(f)] = tot.injected[faultName(f)];
    inj["garbage_sends"] = tot.garbageSends;
    inj["delay_sends"] = tot.delaySends;
    o["faults_injected"] = inj;
    o["faults_not_reached"] = tot.unfired;
    QJsonObject causes;
    for (const auto& [k, v] : tot.stopCause) causes[QString::fromStdString(k)] = v;
    o["stops"] = tot.stops;
    o["stop_causes"] = causes;
    o["unplanned_stops"] = tot.unplannedStops;
    o["resumes"] = tot.resumes;
    o["reconnects"] = tot.reconnects;
    o["waypoints"] = tot.waypoints;
    o["ma_sent"] = tot.maSent;
    o["executed"] = tot.executed;
    o["reached_not_resent"] = tot.skippedReached;
    o["lost"] = tot.lost;
    o["duplicated"] = tot.duplicated;
    o["out_of_order"] = tot.outOfOrder;
    o["wrong_last_ack"] = tot.wrongLastAck;
    o["failures"] = tot.failures;
    o["time_scale"] = cfg.timeScale;
    o["timeout_margin_ms"] = cfg.marginS * 1000.0;
    o["ok"] = clean(tot);
    return o;
}

// Every send in turn, with the progress line on a terminal (a plain line every 100 sends otherwise).
void runSends(const SoakOptions& opt, Totals& tot) {
    Progress progress("serial-soak", opt.count);
    progress.setLogEvery(100);
    for (long long i = 0; i < opt.count; ++i) {
        const std::uint64_t sd = opt.seed0 + static_cast<std::uint64_t>(i);
        progress.update(
            i, "seed " + std::to_string(sd) + ", " + std::to_string(tot.failedSends) + " problem(s)");
        if (opt.cfg.verbose) progress.clear();  // the send prints its own line
        const std::string problem = runSend(sd, opt.cfg, tot);
        if (problem.empty()) continue;
        progress.clear();
        std::fprintf(stderr, "hppm serial-soak: seed %llu: %s\n", static_cast<unsigned long long>(sd),
                     problem.c_str());
    }
    progress.finish();
}

}  // namespace

int cmdSerialSoak(const QStringList& args) {
    SoakOptions opt;
    if (const int exit = parseOptions(args, opt); exit >= 0) return exit;
    Totals tot;
    QElapsedTimer wall;
    wall.start();
    runSends(opt, tot);
    const double secs = static_cast<double>(wall.elapsed()) / 1000.0;
    printSummary(opt, tot, secs);
    if (!opt.json.isEmpty()) {
        const QByteArray j = QJsonDocument(summaryJson(opt, tot, secs)).toJson(QJsonDocument::Indented);
        if (const std::string err = io::saveJson(j, opt.json); !err.empty()) return inputError(err);
    }
    return clean(tot) ? kOk : kFailed;
}

}  // namespace hppm::cli
