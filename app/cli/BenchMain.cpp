// hppm-bench: the benchmark executable. It carries the allocation hook (AllocHook), which must not be in the
// hppm CLI or the studio; `hppm bench ...` execs this binary with the same arguments.
#include <QCoreApplication>
#ifdef HPPM_BENCH_PLOT
#include <QApplication>
#endif
#include <memory>

#include "Cli.h"

int main(int argc, char** argv) {
    // --plot renders with QCustomPlot, which needs a widget application; offscreen unless told otherwise.
    std::unique_ptr<QCoreApplication> app;
#ifdef HPPM_BENCH_PLOT
    bool wantsPlot = false;
    for (int i = 1; i < argc; ++i) wantsPlot = wantsPlot || QByteArray(argv[i]).startsWith("--plot");
    if (wantsPlot) {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
        app = std::make_unique<QApplication>(argc, argv);
    }
#endif
    if (!app) app = std::make_unique<QCoreApplication>(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hppm-bench"));
    QStringList args = QCoreApplication::arguments();
    args[0] = QStringLiteral("hppm bench");
    return hppm::cli::cmdBench(args);
}
