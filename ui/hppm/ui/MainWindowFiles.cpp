// The main window's files: open, save, recent files, exports, the title, close and drop.
#include <qcustomplot.h>

#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QRegularExpression>
#include <QSettings>
#include <QSpinBox>

#include "hppm/io/PathCsv.h"
#include "hppm/io/Save.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PictureSave.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanHistory.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

namespace {
constexpr int kMaxRecent = 8;

QString suffixOf(const QString& path) {
    return QFileInfo(path).suffix().toLower();
}
}  // namespace

void MainWindow::updateTitle() {
    setWindowTitle(QStringLiteral("%1[*] — HPPM Studio").arg(m_doc->displayName()));
    setWindowModified(m_doc->isModified());
}

bool MainWindow::maybeDiscard() {
    if (!m_confirmDiscard || !m_doc->isModified()) return true;
    const auto b = QMessageBox::question(this, tr("Unsaved changes"),
                                         tr("%1 has unsaved changes. Save them?").arg(m_doc->displayName()),
                                         QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (b == QMessageBox::Cancel) return false;
    if (b == QMessageBox::Save) {
        saveFile(false);
        return !m_doc->isModified();
    }
    return true;
}

QString MainWindow::openFile(const QString& pathOrName) {
    const QString err = m_doc->load(pathOrName);
    if (!err.isEmpty()) {
        m_statusResult->setText(tr("Could not open: %1").arg(err));
        if (isVisible()) {
            auto* box = new QMessageBox(QMessageBox::Warning, tr("Could not open scenario"), err,
                                        QMessageBox::Ok, this);
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();  // non-modal: the caller (and tests) never block on it
        }
        return err;
    }
    forgetResults();
    m_workspace->setSelectedObstacle(-1);
    m_workspace->fitToView();
    if (QFileInfo::exists(pathOrName)) {
        m_lastDir = QFileInfo(pathOrName).absolutePath();
        addRecent(QFileInfo(pathOrName).absoluteFilePath());
    }
    return {};
}

void MainWindow::saveFile(bool askPath) {
    QString path = m_doc->filePath();
    if (askPath || path.isEmpty()) {
        path = QFileDialog::getSaveFileName(this, tr("Save scenario"), m_lastDir, tr("Scenarios (*.json)"));
        if (path.isEmpty()) return;
        if (suffixOf(path).isEmpty()) path += QStringLiteral(".json");
    }
    const QString err = m_doc->saveAs(path);
    if (!err.isEmpty()) {
        QMessageBox::warning(this, tr("Could not save"), err);
        return;
    }
    m_lastDir = QFileInfo(path).absolutePath();
    addRecent(m_doc->filePath());
    m_statusResult->setText(tr("Saved %1").arg(path));
}

void MainWindow::addRecent(const QString& path) {
    m_recent.removeAll(path);
    m_recent.prepend(path);
    while (m_recent.size() > kMaxRecent) m_recent.removeLast();
    rebuildRecentMenu();
    if (m_useSettings) {
        QSettings st;
        st.setValue(QStringLiteral("recentFiles"), m_recent);
        st.setValue(QStringLiteral("lastDir"), m_lastDir);
    }
}

void MainWindow::rebuildRecentMenu() {
    m_recentMenu->clear();
    for (const QString& f : m_recent) {
        m_recentMenu->addAction(f, this, [this, f] {
            if (maybeDiscard()) openFile(f);
        });
    }
    m_recentMenu->setEnabled(!m_recent.isEmpty());
}

QSize MainWindow::defaultExportSize(int what) const {
    // At least print-sized, and never smaller than on screen: the plot's legend is laid out for the size
    // drawn, so a screen-sized plot could cut it.
    const QSize screen = what == 0 ? m_workspace->size() : m_plots->currentPlot()->size();
    return screen.expandedTo(what == 0 ? QSize(1200, 900) : QSize(1200, 700));
}

QString MainWindow::exportWorkspace(const QString& path, ImageOptions o) {
    const QString suf = suffixOf(path);
    if (!o.size.isValid()) o.size = m_workspace->size();
    const QSize view = m_workspace->size();
    // The scene as on screen, scaled to fit the picture (lines and text grow with it), centred.
    const double k = std::min(o.size.width() / double(view.width()), o.size.height() / double(view.height()));
    auto paintScaled = [&](QPainter& p) {
        p.translate((o.size.width() - k * view.width()) / 2.0, (o.size.height() - k * view.height()) / 2.0);
        p.scale(k, k);
        m_workspace->paintScene(p, view);
    };
    auto paint = [&](QPaintDevice& d) {
        QPainter p;
        if (!p.begin(&d)) return false;
        paintScaled(p);
        return true;
    };
    std::string err;
    if (suf == QLatin1String("png")) {
        QImage img(o.size, QImage::Format_ARGB32_Premultiplied);
        img.fill(Qt::white);
        {
            QPainter p(&img);
            p.setRenderHint(QPainter::Antialiasing);
            paintScaled(p);
        }
        img.setDotsPerMeterX(static_cast<int>(std::lround(o.dpi / 0.0254)));
        img.setDotsPerMeterY(static_cast<int>(std::lround(o.dpi / 0.0254)));
        err = savePng(img, path);
    } else if (suf == QLatin1String("pdf")) {
        err = savePdf(path, o.size, paint);
    } else if (suf == QLatin1String("svg")) {
        err = saveSvg(path, o.size, tr("HPPM Studio workspace"), paint);
    } else {
        return tr("%1: unknown image type '%2' (use .png, .pdf or .svg)").arg(path, suf);
    }
    return QString::fromStdString(err);
}

QString MainWindow::exportPlot(const QString& path, ImageOptions o) {
    QCustomPlot* plot = m_plots->currentPlot();
    const QString suf = suffixOf(path);
    if (!o.size.isValid()) o.size = defaultExportSize(1);
    const int w = std::max(400, o.size.width()), h = std::max(250, o.size.height());
    std::string err;
    auto paint = [&](QPaintDevice& d) {
        QCPPainter p;
        if (!p.begin(&d)) return false;
        p.setMode(QCPPainter::pmVectorized);
        p.setMode(QCPPainter::pmNoCaching);
        plot->toPainter(&p, w, h);
        return true;
    };
    if (suf == QLatin1String("png")) {
        QImage img = plot->toPixmap(w, h).toImage();  // laid out again at this size: the legend fits
        img.setDotsPerMeterX(static_cast<int>(std::lround(o.dpi / 0.0254)));
        img.setDotsPerMeterY(static_cast<int>(std::lround(o.dpi / 0.0254)));
        err = savePng(img, path);
    } else if (suf == QLatin1String("pdf")) {
        err = savePdf(path, QSize(w, h), paint);
    } else if (suf == QLatin1String("svg")) {
        err = saveSvg(path, QSize(w, h), {}, paint);
    } else {
        return tr("%1: unknown image type '%2' (use .png, .pdf or .svg)").arg(path, suf);
    }
    return QString::fromStdString(err);
}

std::optional<ImageOptions> MainWindow::askImageOptions(int what, const QString& path) {
    QDialog dlg(this);
    dlg.setWindowTitle(what == 0 ? tr("Workspace image size") : tr("Plot image size"));
    auto* form = new QFormLayout(&dlg);
    const QSize def = defaultExportSize(what);
    auto* width = new QSpinBox(&dlg);
    auto* height = new QSpinBox(&dlg);
    for (QSpinBox* b : {width, height}) {
        b->setRange(100, 20000);
        b->setSuffix(tr(" px"));
    }
    width->setValue(def.width());
    height->setValue(def.height());
    auto* dpi = new QSpinBox(&dlg);
    dpi->setRange(36, 1200);
    dpi->setValue(150);
    dpi->setSuffix(tr(" dpi"));
    dpi->setToolTip(tr("Stored in the PNG: the size it prints at"));
    auto* print = new QLabel(&dlg);
    print->setObjectName(QStringLiteral("printSize"));
    auto updatePrint = [=] {
        print->setText(tr("prints %1 × %2 cm")
                           .arg(2.54 * width->value() / dpi->value(), 0, 'f', 1)
                           .arg(2.54 * height->value() / dpi->value(), 0, 'f', 1));
    };
    for (QSpinBox* b : {width, height, dpi}) connect(b, &QSpinBox::valueChanged, &dlg, updatePrint);
    updatePrint();
    form->addRow(tr("Width"), width);
    form->addRow(tr("Height"), height);
    if (suffixOf(path) == QLatin1String("png")) {
        form->addRow(tr("Resolution"), dpi);
        form->addRow(QString(), print);
    } else {
        print->hide();
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    form->addRow(buttons);
    if (dlg.exec() != QDialog::Accepted) return std::nullopt;
    return ImageOptions{QSize(width->value(), height->value()), dpi->value()};
}

QString MainWindow::exportWarning() const {
    const PlanHistory& h = *m_history;
    if (!h.hasResult()) return {};
    if (!h.lastVerified() && h.exported())
        return tr(
            "This path is a failed attempt: it was not verified and does not reach the goal safely. "
            "Do not send it to a robot.");
    if (h.stale())
        return tr(
            "The current scene's plan failed: the path exported is the last verified one, planned "
            "before your latest changes. It may not be safe in the scene as it is now.");
    return {};
}

QString MainWindow::exportPathCsv(const QString& path) {
    const PlanResult* r = m_history->exported();
    if (!r) return tr("there is no path to export yet");
    // Said in the file: the angles are absolute link angles, not joint angles (the reader skips '#' lines).
    const std::string about = "HPPM path of " + m_doc->scenario().name +
                              ": lambda = the homotopy parameter; one column per link = its absolute angle "
                              "from +x, radians (not the joint angle relative to the parent)";
    return QString::fromStdString(
        io::saveBytes(io::pathCsv(m_doc->scenario().arm, r->path, r->lambda, about), path));
}

QString MainWindow::withFilterSuffix(const QString& path, const QString& selectedFilter) {
    if (!QFileInfo(path).suffix().isEmpty()) return path;
    // "PNG (*.png)" -> ".png": a name typed without an extension gets the chosen type's.
    const qsizetype star = selectedFilter.indexOf(QStringLiteral("*."));
    if (star < 0) return path;
    const qsizetype end = selectedFilter.indexOf(QRegularExpression(QStringLiteral("[ );]")), star);
    return path + selectedFilter.mid(star + 1, end < 0 ? -1 : end - star - 1);
}

void MainWindow::exportDialog(int what) {
    const QString filter = what == 2 ? tr("CSV (*.csv)") : tr("PNG (*.png);;PDF (*.pdf);;SVG (*.svg)");
    const QString title = what == 0   ? tr("Export the workspace as an image")
                          : what == 1 ? tr("Export the plot as an image")
                                      : tr("Export the path as CSV");
    QString selected;
    QString path = QFileDialog::getSaveFileName(this, title, m_lastDir, filter, &selected);
    if (path.isEmpty()) return;
    path = withFilterSuffix(path, selected.isEmpty() ? filter : selected);
    const QString warning = what == 2 ? exportWarning() : QString();
    if (!warning.isEmpty() && QMessageBox::warning(this, tr("Export an unverified path?"), warning,
                                                   QMessageBox::Save | QMessageBox::Cancel,
                                                   QMessageBox::Cancel) != QMessageBox::Save)
        return;
    std::optional<ImageOptions> image;
    if (what != 2 && !(image = askImageOptions(what, path))) return;
    const QString err = what == 0   ? exportWorkspace(path, *image)
                        : what == 1 ? exportPlot(path, *image)
                                    : exportPathCsv(path);
    if (!err.isEmpty()) {
        QMessageBox::warning(this, tr("Export failed"), err);
    } else {
        m_statusResult->setText(warning.isEmpty()
                                    ? tr("Exported %1").arg(path)
                                    : tr("Exported %1 (not verified for this scene)").arg(path));
    }
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeDiscard()) {
        e->ignore();
        return;
    }
    if (m_useSettings) {
        QSettings st;
        st.setValue(QStringLiteral("geometry"), saveGeometry());
        st.setValue(QStringLiteral("windowState"), saveState());
        st.setValue(QStringLiteral("lastDir"), m_lastDir);
    }
    m_anim->pause();
    m_plan->cancel();
    emit closeAccepted();
    e->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
    const auto urls = e->mimeData()->urls();
    if (!urls.isEmpty() && urls.first().isLocalFile()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
    const auto urls = e->mimeData()->urls();
    if (urls.isEmpty() || !urls.first().isLocalFile()) return;
    if (maybeDiscard()) openFile(urls.first().toLocalFile());
    e->acceptProposedAction();
}

}  // namespace hppm::ui
