// The scaling plot: two log-log panels (us per sphere vs links, vs obstacles), QCustomPlot rendered
// offscreen.
#include <qcustomplot.h>

#include "BenchScenarios.h"
#include "hppm/ui/PictureSave.h"

namespace hppm::cli {

std::string plotScaling(const std::vector<ScalingSeries>& series, const QString& file) {
    if (!qobject_cast<QApplication*>(QCoreApplication::instance())) {
        return "--plot needs a widget application (hppm-bench creates one when --plot is given)";
    }
    QCustomPlot plot;
    plot.resize(1200, 500);
    plot.setAutoAddPlottableToLegend(false);
    plot.plotLayout()->clear();
    const QList<QColor> colours{Qt::darkBlue, Qt::darkRed, Qt::darkGreen, QColor(200, 120, 0)};
    QCPAxisRect* panels[2] = {new QCPAxisRect(&plot), new QCPAxisRect(&plot)};
    plot.plotLayout()->addElement(0, 0, panels[0]);
    plot.plotLayout()->addElement(0, 1, panels[1]);
    const char* xl[2] = {"links (4 obstacles)", "obstacles (10 links)"};
    for (int k = 0; k < 2; ++k) {
        auto* r = panels[k];
        r->axis(QCPAxis::atBottom)->setLabel(QString::fromLatin1(xl[k]));
        r->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("µs per sphere (median)"));
        for (auto t : {QCPAxis::atBottom, QCPAxis::atLeft}) {
            r->axis(t)->setScaleType(QCPAxis::stLogarithmic);
            r->axis(t)->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
        }
        auto* legend = new QCPLegend;
        r->insetLayout()->addElement(legend, Qt::AlignTop | Qt::AlignLeft);
        legend->setLayer(QStringLiteral("legend"));
    }
    int ci[2] = {0, 0};
    for (const auto& s : series) {
        const int k = s.byLinks ? 0 : 1;
        auto* r = panels[k];
        QCPGraph* g = plot.addGraph(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
        g->setData(QVector<double>(s.x.begin(), s.x.end()), QVector<double>(s.y.begin(), s.y.end()));
        g->setName(QString::fromStdString(s.label));
        g->setPen(QPen(colours[ci[k]++ % colours.size()], 2));
        g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 6));
        auto* legend = qobject_cast<QCPLegend*>(r->insetLayout()->elementAt(0));
        if (legend) g->addToLegend(legend);
        g->rescaleAxes(ci[k] > 1);
    }
    for (auto* r : panels) {
        for (auto t : {QCPAxis::atBottom, QCPAxis::atLeft}) {
            const QCPRange rg = r->axis(t)->range();
            r->axis(t)->setRange(rg.lower / 1.5, rg.upper * 1.5);
        }
    }
    return ui::savePng(plot.toPixmap(1200, 500).toImage(), file);
}

}  // namespace hppm::cli
