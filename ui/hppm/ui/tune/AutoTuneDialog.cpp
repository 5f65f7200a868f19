#include "hppm/ui/tune/AutoTuneDialog.h"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

#include "hppm/tune/AutoTune.h"

namespace hppm::ui {

namespace {
// "(0.12, -0.48, …)": the first components of a direction, enough to tell planes apart.
QString shortVector(const Vec& d) {
    QStringList parts;
    const int n = std::min<int>(static_cast<int>(d.size()), 5);
    for (int i = 0; i < n; ++i) parts << QString::number(d[i], 'f', 2);
    if (d.size() > n) parts << QStringLiteral("…");
    return QStringLiteral("(%1)").arg(parts.join(QStringLiteral(", ")));
}
}  // namespace

AutoTuneDialog::AutoTuneDialog(double budgetSeconds, quint64 seed, QWidget* parent)
    : QDialog(parent), m_budget(budgetSeconds) {
    setWindowTitle(tr("Auto-tune"));
    setWindowModality(Qt::WindowModal);
    auto* lay = new QVBoxLayout(this);
    auto* intro = new QLabel(
        tr("Searching homotopy planes (aux rows), repulsion values and points per link until the exact "
           "verifier accepts the plan. The C-space dock shows the plane being screened."),
        this);
    intro->setWordWrap(true);
    lay->addWidget(intro);
    auto* form = new QFormLayout;
    m_stage = new QLabel(tr("starting"), this);
    m_counts = new QLabel(this);
    m_plane = new QLabel(tr("—"), this);
    m_time = new QLabel(this);
    form->addRow(tr("Stage:"), m_stage);
    form->addRow(tr("Progress:"), m_counts);
    form->addRow(tr("Plane:"), m_plane);
    form->addRow(tr("Time:"), m_time);
    lay->addLayout(form);
    m_bar = new QProgressBar(this);
    m_bar->setRange(0, std::max(1, static_cast<int>(budgetSeconds * 10)));
    m_bar->setTextVisible(false);
    lay->addWidget(m_bar);
    auto* seedLabel = new QLabel(tr("Seed %1 (the same seed gives the same result)").arg(seed), this);
    seedLabel->setStyleSheet(QStringLiteral("color: rgb(90,90,90)"));
    lay->addWidget(seedLabel);
    auto* buttons = new QDialogButtonBox(this);
    m_cancel = buttons->addButton(QDialogButtonBox::Cancel);
    lay->addWidget(buttons);
    connect(m_cancel, &QPushButton::clicked, this, &AutoTuneDialog::reject);
    setProgress({});
    m_clock.start();
    m_timer = new QTimer(this);
    m_timer->setInterval(200);
    connect(m_timer, &QTimer::timeout, this, &AutoTuneDialog::tick);
    m_timer->start();
    tick();
    setMinimumWidth(460);
}

void AutoTuneDialog::setProgress(const tune::TuneProgress& p) {
    if (m_cancel->isEnabled())  // after Cancel the stage stays "cancelling…"
        m_stage->setText(p.stage.empty() ? tr("starting") : QString::fromStdString(p.stage));
    m_counts->setText(tr("%1 planes screened, %2 connected, %3 candidates tracked\nguide path: %4; via poses "
                         "inserted: %5")
                          .arg(p.planesTried)
                          .arg(p.planesConnected)
                          .arg(p.candidatesTracked)
                          .arg(p.guide ? tr("%1 vertices").arg(p.guide->size()) : tr("none yet"))
                          .arg(p.vias.size()));
    if (p.plane >= 0) {
        m_plane->setText(tr("#%1 %2, d = %3")
                             .arg(p.plane)
                             .arg(p.connected ? tr("connects start and goal") : tr("does not connect"))
                             .arg(shortVector(p.direction)));
    }
}

QString AutoTuneDialog::stageText() const {
    return m_stage->text();
}

QString AutoTuneDialog::countsText() const {
    return m_counts->text();
}

void AutoTuneDialog::tick() {
    const double t = static_cast<double>(m_clock.elapsed()) * 1e-3;
    m_time->setText(tr("%1 s of %2 s budget").arg(t, 0, 'f', 1).arg(m_budget, 0, 'g', 4));
    m_bar->setValue(std::min(m_bar->maximum(), static_cast<int>(t * 10)));
}

void AutoTuneDialog::reject() {
    // Stay open until the run has really stopped (the owner closes the dialog then).
    if (!m_cancel->isEnabled()) return;
    m_cancel->setEnabled(false);
    m_stage->setText(tr("cancelling…"));
    emit cancelRequested();
}

}  // namespace hppm::ui
