// hppm-cspace-png: `hppm cspace` with the picture. The same command as hppm's (CSpace.cpp, built here with
// HPPM_CSPACE_PNG), plus the QCustomPlot drawing of CSpacePlot, which needs a (offscreen) QApplication.

#include "CSpacePng.h"

#include <qcustomplot.h>

#include <QApplication>

#include "Cli.h"
#include "hppm/ui/PictureSave.h"
#include "hppm/ui/cspace/CSpacePlot.h"

namespace hppm::cli {

std::string writeCSpacePng(const CSpaceScene& scene, CSpaceHeat heat, int width, int height,
                           const QString& file) {
    ui::CSpaceLayers layers;
    layers.heat = heat == CSpaceHeat::GSign  ? ui::Heat::GSign
                  : heat == CSpaceHeat::None ? ui::Heat::None
                                             : ui::Heat::Field;
    QCustomPlot plot;
    plot.resize(width, height);
    ui::CSpacePlot drawer(&plot);
    drawer.show(scene, layers);
    return ui::savePng(plot.toPixmap(width, height).toImage(), file);
}

}  // namespace hppm::cli

int main(int argc, char** argv) {
    // QCustomPlot draws with widgets: offscreen when there is no display.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
        qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    QApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hppm"));
    QStringList args = QCoreApplication::arguments();
    args[0] = QStringLiteral("hppm cspace");
    return hppm::cli::cmdCSpace(args);
}
