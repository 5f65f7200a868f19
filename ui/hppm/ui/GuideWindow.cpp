#include "hppm/ui/GuideWindow.h"

#include <QDesktopServices>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace hppm::ui {

namespace {
// The guide's pages come from the resources (:/guide/...); its pictures from the source tree's docs/images
// when it is there (they are not compiled in).
class GuideBrowser : public QTextBrowser {
public:
    using QTextBrowser::QTextBrowser;

protected:
    QVariant loadResource(int type, const QUrl& name) override {
        QVariant v = QTextBrowser::loadResource(type, name);
#ifdef HPPM_DOCS_DIR
        if (v.isNull() && type == QTextDocument::ImageResource) {
            QFile f(QStringLiteral(HPPM_DOCS_DIR "/") + name.path().section(QLatin1Char('/'), -2));
            if (f.open(QIODevice::ReadOnly)) v = f.readAll();
        }
#endif
        return v;
    }
};
}  // namespace

void showGuide(QWidget* parent, const QString& page) {
    const QUrl url(QStringLiteral("qrc:/guide/") + page);
    if (auto* open = parent->findChild<QDialog*>(QStringLiteral("guideWindow"), Qt::FindDirectChildrenOnly)) {
        if (auto* b = open->findChild<QTextBrowser*>()) b->setSource(url, QTextDocument::MarkdownResource);
        open->raise();
        open->activateWindow();
        return;
    }
    auto* dlg = new QDialog(parent);
    dlg->setObjectName(QStringLiteral("guideWindow"));
    dlg->setAttribute(Qt::WA_DeleteOnClose);
    dlg->setWindowTitle(QObject::tr("HPPM Studio — User guide"));
    auto* lay = new QVBoxLayout(dlg);
    auto* browser = new GuideBrowser(dlg);
    browser->setOpenExternalLinks(true);
    browser->setSource(url, QTextDocument::MarkdownResource);
    lay->addWidget(browser, 1);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dlg);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dlg, &QDialog::close);
    lay->addWidget(buttons);
    dlg->resize(900, 700);
    dlg->show();
}

}  // namespace hppm::ui
