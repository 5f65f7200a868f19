#pragma once
// hppm tune-suite's rows and report (TuneSuite.cpp runs the suite, TuneSuiteReport.cpp prints and writes
// it). Part of the hppm CLI; not an API.

#include <QString>
#include <string>
#include <vector>

#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Suite.h"

namespace hppm::cli::suite {

struct SuiteArgs {
    int n = 50;
    qulonglong sd = 1;
    double b = 10, pl = 10, ol = 5;
    int rowCap = 3000;
    bool noSplit = false, noGuide = false;
    tune::SuiteFamily fam = tune::SuiteFamily::Connected;
    tune::FamilyOptions fo;
    QString json, save;  // empty = not asked for
};

/// One scenario of the suite: plain planning, hppm tune and OMPL on it.
struct Entry {
    int index = 0;
    std::string name;
    int links = 0, obstacles = 0;
    bool straightLineFree = false;
    int attempts = 0;
    double generateSeconds = 0;
    bool plainOk = false;
    std::string plainStatus;
    double plainSeconds = 0;
    bool tuneOk = false;
    double tuneSeconds = 0;
    int planesTried = 0, planesConnected = 0, candidates = 0;
    std::string tuneReason;
    int vias = 0;                            // via poses the tuner inserted
    double tuneLength = 0, tuneMaxStep = 0;  // the tuned path: joint-space length, largest joint step (rad)
    bool omplRun = false, omplOk = false;
    double omplSeconds = 0;
    int outside = 0;   // rows of the verified paths (plain, tuned, OMPL) outside the file's joint limits
    int crossing = 0;  // places of those paths where links that share no joint cross (self-collision on)
    double omplLength = 0, omplMaxStep = 0;
    std::string omplStatus;
    tune::TuneStages stages;  // where the tuning time went
};
/// Counts over the suite.
struct Totals {
    int m = 0, missing = 0, plainOk = 0, tuneOk = 0, omplOk = 0, lineFree = 0, rescued = 0, either = 0;
    int outside = 0, crossing = 0;
    std::vector<double> tuneAll, tuneOkTimes;
};

/// Nearest-rank percentile of a non-empty list, q in [0, 1].
double percentile(std::vector<double> v, double q);
/// One entry's line of the table.
void printRow(const Entry& e);
/// The counts over the entries (`missing`: indices the generator found no scene for).
Totals tally(const std::vector<Entry>& entries, int missing);
/// The summary after the table: counts, tuning times, the stage table, the first-path table.
void printSummary(const SuiteArgs& a, const std::vector<Entry>& entries, const Totals& t, bool ompl,
                  double seconds);
/// Writes --json; an exit code.
int writeJson(const SuiteArgs& a, const std::vector<Entry>& entries, const Totals& t, bool ompl,
              double seconds);

}  // namespace hppm::cli::suite
